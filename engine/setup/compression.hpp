// Dense starts beyond the packers' reach: a loose packing, sheared, is compressed affinely to
// the target volume fraction (as LAMMPS' fix deform does), and the compressed state becomes
// the packing of the run. Shear lets the particles rearrange while the box shrinks, so the
// suspension reaches states (rods at phi 0.65) that a static packer cannot.
#pragma once

#include "core/scene.hpp"
#include "setup/packing.hpp"
#include "setup/rod_packing.hpp"

namespace densus {

// Shrinks Ly (Scene::set_box_height, every step) so that phi rises linearly in time from the
// scene's to `phi` over `strain` (max shear rate x time), running the scene's engines; the
// clock then restarts at step 0. The shear then goes on at the final height until the
// Lees-Edwards offset wraps to 0, so that the result is a periodic packing with aligned images
// (up to Lx / Ly more strain). The scene's flow must be simple shear. Throws if phi is not
// above the scene's, or if a pair overlaps by more than `max_overlap` a' at the end.
void compress_to(Scene& scene, double phi, double strain, double max_overlap = 0.1);

// The scene's free spheres as a packing (its box, phi, smallest surface gap; negative where
// spheres overlap), for a scene without rigid bodies.
Packing sphere_packing_of(const Scene& scene);
// The scene's rods (centres, orientations, shape) and free spheres as a rod packing.
RodPacking rod_packing_of(const Scene& scene);

}  // namespace densus
