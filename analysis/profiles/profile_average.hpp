// Profiles of one state point averaged over independent runs (seeds): `densus-analyze
// profiles A.h5 B.h5 ... -o avg.h5`.
//
// The runs must share box, bins, du window, pressure mode, flow and material (nominal phi,
// mu_p, kappa or shear rate). Run k carries weight w_k = its number of averaged snapshots, so
// that the linear columns (n, phi, phi_overlap, sigma, P_local and the whole-box phi, du,
// sigma) are the means over the pooled snapshots; u_x and du, ratio estimators per particle,
// are weighted by w_k n_k,b (the pooled <sum u>/<n>). The derived columns follow from the
// averaged ones by the single-run formulas (profiles.hpp): gammadot the central difference of
// u_x, P the box mean (uniform) or P_local, mu = sigma_xy/P, J = eta |gammadot|/P,
// Theta_s = eta du/(a P). The mean phi over the bins therefore equals the averaged box phi
// (mass is conserved), and the average of identical runs is that run.
//
// Error of each value: the larger of
//   block   sqrt(sum_k (W_k e_k)^2) / sum_k W_k     (the runs' own blocking errors, independent)
//   spread  sqrt(K/(K-1) sum_k W_k^2 (q_k - qbar)^2) / sum_k W_k   (standard error of the mean
//           from the scatter between the runs; W_k/sum W = 1/K gives s/sqrt(K))
// The spread estimates the whole error of the mean, seed-to-seed variation included, but with
// few runs (K = 2: one degree of freedom) it can come out near zero by chance; the block error,
// which misses the seed-to-seed part, is its floor (a random-effects estimate with a
// non-negative between-run variance).
#pragma once

#include <string>
#include <vector>

#include "profiles/profiles.hpp"

namespace densus::analysis {

struct ProfileInput {
  ProfileResult result;
  ProfileRunInfo info;
};

// Throws InputError naming the first run that does not match the first (box, bins, flow, ...).
ProfileResult average_profiles(const std::vector<ProfileInput>& runs, ProfileRunInfo& info);

}  // namespace densus::analysis
