// Momentum-conserving (Irving–Kirkwood) binning of pair stresses in y.
//
// A pair (i, j) with separation r = r_j - r_i and force F on j from i contributes -r_a F_b to
// the virial. The line split spreads it over the bins crossed by the segment from y_i to
// y_i + r_y in proportion to the length of the segment inside each bin; the result, divided by
// V_b, is exactly the bin average of the method-of-planes stress
//     sigma_yb(y) = -(1/A) sum_{pairs crossing y} sgn(r_y) F_b ,
// whose jump across a slab equals the net pair force on the particles inside it.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "profile/slab_bins.hpp"

namespace densus::analysis {

struct PairForce {
  double yi = 0;                  // y of particle i (any periodic image)
  std::array<double, 3> r{};      // r_j - r_i (minimum image)
  std::array<double, 3> force{};  // force on j from i
};

using profile::SlabGeometry;  // nbins slabs across y (common/profile/slab_bins.hpp)

// Line-split stress per bin, flattened [nbins][3][3], already divided by V_b.
std::vector<double> line_split_stress(const std::vector<PairForce>& pairs, const SlabGeometry& g);

// Binning by particle centre, as the paper does with S_i: each end of the pair receives half
// of -r_a F_b in the bin of its own centre (for tests and comparisons with the line split).
std::vector<double> centre_split_stress(const std::vector<PairForce>& pairs, const SlabGeometry& g);

// Method-of-planes traction sigma_y. (3 components) at the plane y (periodic).
std::array<double, 3> plane_stress(const std::vector<PairForce>& pairs, const SlabGeometry& g,
                                   double y);

}  // namespace densus::analysis
