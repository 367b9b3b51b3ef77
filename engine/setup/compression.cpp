#include "setup/compression.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/errors.hpp"
#include "core/neighbour_list.hpp"
#include "core/sanity_check.hpp"

namespace densus {

namespace {
// Smallest surface gap between spheres of different bodies (free spheres: body -1), over the
// pairs within 0.5 a' of contact.
double smallest_gap(const Scene& s) {
  const Particles& p = s.particles;
  NeighbourList nl(0.5, 0.0);
  nl.build(p, s.box);
  double gap = std::numeric_limits<double>::infinity();
  const auto& off = nl.offsets();
  for (Index i = 0; i + 1 < static_cast<Index>(off.size()); ++i)
    for (std::int64_t k = off[i]; k < off[i + 1]; ++k) {
      const Index j = nl.partners()[k];
      if (p.body[i] >= 0 && p.body[i] == p.body[j]) continue;
      Vec3 d = p.x[j] - p.x[i];
      s.box.minimum_image(d);
      gap = std::min(gap,
                     (d.norm() - p.radius[i] - p.radius[j]) / std::min(p.radius[i], p.radius[j]));
    }
  return gap;
}
// Shears on at the final height until the Lees-Edwards offset passes a multiple of Lx, then
// takes out the remainder (less than one step's shift) by an affine shear of the particles:
// the configuration is then periodic with aligned images (offset 0), as a packing must be
// for a scene that starts without an offset or with another flow.
void align_images(Scene& s) {
  const double lx = s.box.edges().x(), ly = s.box.edges().y();
  if (s.box.le_velocity() == 0) return;
  const double turns = std::floor(s.box.unwrapped_offset() / lx);
  while (std::floor(s.box.unwrapped_offset() / lx) == turns) s.run(1);
  const double rest = s.box.unwrapped_offset() - lx * std::nearbyint(s.box.unwrapped_offset() / lx);
  for (Index i = 0; i < s.particles.size(); ++i)
    if (s.particles.body[i] < 0) s.particles.x[i].x() -= rest * s.particles.x[i].y() / ly;
  for (Index b = 0; b < s.bodies.size(); ++b) s.bodies.x[b].x() -= rest * s.bodies.x[b].y() / ly;
  s.box.set_le_offset(0.0);
  Vec3 v = Vec3::Zero();                          // the packing keeps no velocities
  for (Index i = 0; i < s.particles.size(); ++i)  // x may have left [0, Lx)
    if (s.particles.body[i] < 0) s.box.wrap(s.particles.x[i], v, s.particles.image[i]);
  for (Index b = 0; b < s.bodies.size(); ++b) s.box.wrap(s.bodies.x[b], v, s.bodies.image[b]);
  s.bodies.place_all_members(s.particles, s.box);
}
}  // namespace

void compress_to(Scene& scene, double phi, double strain, double max_overlap) {
  const double phi0 = scene.observables().phi;
  require(std::isfinite(phi) && phi > phi0, "compression target phi", phi,
          "above the starting packing's " + std::to_string(phi0));
  require(std::isfinite(strain) && strain > 0, "compression strain", strain, "> 0");
  const double rate = scene.flow().max_shear_rate();
  require(rate > 0, "shear rate during compression", rate, "> 0");
  const auto steps = static_cast<Index>(std::ceil(strain / (rate * scene.dt())));
  const double ly0 = scene.box.edges().y();
  for (Index k = 1; k <= steps; ++k) {
    scene.run(1);
    const double f = static_cast<double>(k) / static_cast<double>(steps);
    scene.set_box_height(ly0 * phi0 / (phi0 + f * (phi - phi0)));
  }
  align_images(scene);
  const double gap = smallest_gap(scene);
  if (gap < -max_overlap)
    throw BlowUp("compression to phi " + std::to_string(phi) + " left a pair overlapping by " +
                     std::to_string(-gap) + " a' (more than " + std::to_string(max_overlap) +
                     "): compress over a larger strain, or the state is jammed",
                 scene.step());
  scene.set_clock(0, 0.0);
}

Packing sphere_packing_of(const Scene& s) {
  if (s.bodies.size() > 0)
    throw InputError("sphere_packing_of: the scene has rigid bodies (use rod_packing_of)");
  Packing pk;
  pk.box = s.box;
  pk.box.set_le_offset(0.0);
  pk.x = s.particles.x;
  pk.radius = s.particles.radius;
  pk.species = s.particles.species;
  pk.phi = s.solid_volume() / s.box.volume();
  pk.min_gap = smallest_gap(s);
  return pk;
}

RodPacking rod_packing_of(const Scene& s) {
  const RigidBodies& B = s.bodies;
  if (B.size() == 0) throw InputError("rod_packing_of: the scene has no rods");
  RodPacking pk;
  pk.box = s.box;
  pk.box.set_le_offset(0.0);
  pk.shape.n_s = B.n_s[0];
  pk.shape.spacing = B.spacing[0];
  pk.shape.radius = s.particles.radius[static_cast<std::size_t>(B.first[0])];
  for (Index b = 0; b < B.size(); ++b) {
    if (B.n_s[b] != pk.shape.n_s || B.spacing[b] != pk.shape.spacing)
      throw InputError("rod_packing_of: the rods are not all of one shape");
    pk.centre.push_back(B.x[b]);
    pk.orientation.push_back(B.q[b]);
  }
  for (Index i = 0; i < s.particles.size(); ++i)
    if (s.particles.body[i] < 0) {
      pk.sphere_x.push_back(s.particles.x[i]);
      pk.sphere_radius = s.particles.radius[i];
    }
  pk.phi = s.solid_volume() / s.box.volume();
  pk.min_gap = smallest_gap(s);
  return pk;
}

}  // namespace densus
