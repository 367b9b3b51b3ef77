// Per-particle velocity fluctuation of SPEC §6:
//   du_i = |(u_y, u_z)_i - mean over {j : |y_j - y_i| <= Delta (periodic)} of (u_y, u_z)_j| ,
// the window including particle i itself. Particles are sorted by y once (O(N log N)); the
// window means come from prefix sums over the sorted list extended by one period on each side
// and two binary searches per particle.
#pragma once

#include <vector>

namespace densus::analysis {

// y, uy, uz: one entry per particle. Returns du_i in input order; `alone` (optional) counts
// the particles whose window holds no other particle (their du_i is 0 by construction).
std::vector<double> velocity_fluctuation(const std::vector<double>& y,
                                         const std::vector<double>& uy,
                                         const std::vector<double>& uz, double ly, double delta,
                                         std::size_t* alone = nullptr);

}  // namespace densus::analysis
