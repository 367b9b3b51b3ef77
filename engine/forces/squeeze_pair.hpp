// One lubricated pair whose squeeze term is left to a splitting integrator
// (integrate/lubrication_splitting.hpp) instead of being applied as an explicit force.
#pragma once

#include <cstdint>

#include "core/types.hpp"

namespace densus {

// 64 bytes, one cache line: the splitting sweeps read it once per pass.
struct SqueezePair {
  std::int32_t i, j;  // particles, i < j
  std::int64_t slot;  // the pair's index in the neighbour list (its warm-start impulse)
  Vec3 n;             // unit vector from i to j at the start of the step
  double r;           // centre distance: d = r n = r_j - r_i (minimum image), for the stress
  double zeta;        // squeeze resistance 6 pi eta (a_i a_j/(a_i+a_j))^2 / h_eff
  double shift;       // the squeeze acts on (u_j - u_i).n + shift: the Lees-Edwards image
                      // velocity of j, and -h n.E.n with the ambient-strain option
};
static_assert(sizeof(SqueezePair) == 64);

}  // namespace densus
