// Random, overlap-free bidisperse sphere packings made by the engine itself.
//
// Method (soft push-off with staged growth): centres are drawn uniformly in the box; the
// radii, inflated by (1 + inflate), are grown in stages of volume fraction from a dilute
// start to the target, and after each stage the harmonic overlap energy
// U = 1/2 sum max(0, a_i + a_j - r_ij)^2 is minimised with FIRE (Bitzek et al., PRL 97,
// 170201 (2006)). The final stage is converged until every inflated overlap is below half
// the inflation, so the true radii leave every pair a gap >= inflate * min(a_i, a_j).
// Slow growth reaches higher densities than a direct quench; the random close packing of
// this 1:1.4 mixture (~0.64-0.65) is the hard limit, and max_phi() is what we guarantee.
#pragma once

#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/types.hpp"
#include "params/model.hpp"

namespace densus {

struct PackingParams {
  double phi = 0.5;  // target solid volume fraction (exact volume of the spheres)
  double radius_small = model::radius_small;  // a
  double size_ratio = model::size_ratio;      // large / small radius; equal numbers of each
  std::uint64_t seed = 1;
  double inflate = 1e-3;        // relative inflation while packing = minimum final gap / a'
  int max_iterations = 400000;  // FIRE iterations over all stages before giving up

  static constexpr double max_phi() { return 0.635; }
  void validate() const;
};

struct Packing {
  Box box;
  std::vector<Vec3> x;
  std::vector<double> radius;
  std::vector<int> species;  // 0 small, 1 large
  double phi = 0;            // achieved (exact) volume fraction
  double min_gap = 0;        // smallest surface gap found
  int iterations = 0;        // FIRE iterations used
};

// Number of particles (equal numbers of the two sizes; one extra small if odd) whose volume
// fraction in `box` is closest to phi.
Index particles_for_phi(const Box& box, const PackingParams& params);

// Box with edges proportional to `aspect` (e.g. {1, 5, 1}) holding n particles at phi.
Box box_for_particles(Index n, const PackingParams& params, const Vec3& aspect);

Packing random_packing(const Box& box, Index n, const PackingParams& params);

}  // namespace densus
