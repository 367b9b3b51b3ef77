// The measured momentum balance of an inhomogeneous profile (SPEC §8, docs/ANALYSIS.md §5b),
// bin by bin, before any prediction: the stress gradient of the slab against the drag on
// its particles,
//
//   d sigma_xy/dy = (9 eta phi / (2 a^2 l_d)) (u_x - U)      (inertia-free, zero mean drag)
//
// with sigma_xy, phi (by centre: the particles whose drag and stress the bin holds) and u_x
// from the profile, U the imposed flow at the bin centre. A coarse-graining or unit error
// (a wrong stress sign or volume, a velocity offset, a wrong l_d) shows up here.
//
// Two numbers: the RMS of the bin-by-bin residual (centred differences of sigma_xy minus the
// drag) over the RMS of the drag, at a given l_d; and the l_d of an ordinary least-squares fit
// of the integrated balance sigma_xy(y) = C + (1/l_d) G(y), G(y) = int_0^y D dy',
// D = (9 eta phi / (2 a^2)) (u_x - U). The error of 1/l_d is the larger of the profile errors
// propagated through the fit (sigma_xy's and G's, which accumulates the bins' errors of phi
// and u_x) and the scatter of the bins about the line; chi2/dof compares that scatter with
// the profile errors.
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "profiles/profiles.hpp"

namespace densus::analysis {

struct BalanceResult {
  std::vector<double> y, U, ux, phi, dsigma_dy;
  std::vector<double> drag_unit;  // D = (9 eta phi / (2 a^2)) (u_x - U): drag density at l_d = 1
  double ld_fit = std::numeric_limits<double>::quiet_NaN(), ld_fit_err = ld_fit;
  double chi2_dof = ld_fit, offset = ld_fit;  // fit quality and C
  double ld_derived = ld_fit;                 // from the radii (profile's /@drag_length)
  double rel_residual_fit = ld_fit, rel_residual_derived = ld_fit;
  // the residual the profile errors alone give (same normalisation), at the derived l_d (else
  // the fitted): a residual near it is noise, one well above it a systematic imbalance
  double rel_noise = ld_fit;
  std::vector<double> residual_err;   // per bin: the error of dsigma_dy ...
  std::vector<double> drag_unit_err;  // ... and the error of D
};

// RMS over the bins of (dsigma_dy - D / l_d) over the RMS of D / l_d.
double relative_residual(const BalanceResult& b, double ld);
// RMS over the bins of the residual's standard error over the RMS of D / l_d.
double relative_noise(const BalanceResult& b, double ld);

// `U`: the imposed flow at the bin centres of `r`. Throws InputError when the profile has
// fewer than 4 bins or U has the wrong length.
BalanceResult check_balance(const ProfileResult& r, const std::vector<double>& U);

// U_x at the bin centres: kappa sin(2 pi y / Ly) for the sinusoidal flow; for a tabulated
// flow, the table (y ascending within one period, periodic) interpolated linearly.
std::vector<double> sinusoidal_flow(const std::vector<double>& y, double kappa, double ly);
std::vector<double> tabulated_flow(const std::vector<double>& y, const std::vector<double>& ty,
                                   const std::vector<double>& tu, double ly);

// U at the bins of an inhomogeneous profile: from its kappa (sinusoidal) or, for a tabulated
// flow, whose table profile files do not hold, from `table` (CSV with columns y, U). Throws
// InputError naming the file for homogeneous runs, unknown flows and a tabulated flow
// without a table.
std::vector<double> imposed_flow(const ProfileResult& r, const ProfileRunInfo& info,
                                 const std::string& table);

// One line: fitted l_d +- error (chi2/dof), derived l_d, relative residuals and noise.
std::string balance_summary(const BalanceResult& b);

}  // namespace densus::analysis
