// Particle order for memory locality (LAMMPS' atom_modify sort): the pair loop reads the
// partners of each particle, which sit close in memory only if neighbours in space do. A
// packing starts in this order; diffusion, migration, rods or a scene built elsewhere (YADE)
// scramble it, which at N = 64000 makes a step 1.5x slower (bench/README.md).
#pragma once

#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "core/rigid_bodies.hpp"

namespace densus {

// A permutation (new index k <- old order[k]) that sorts particles by slabs in y, then z,
// then cells in x, each of width `cell` (default: the largest diameter). Rigid bodies move as
// one unit, placed by their centre of mass, with their members kept contiguous and in their
// order. Ties keep the current order, so the result depends only on the state.
std::vector<Index> spatial_order(const Particles& p, const RigidBodies& bodies, const Box& box,
                                 double cell = 0);

}  // namespace densus
