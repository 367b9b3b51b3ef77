// A nonlocal closure for Theta_s, next to the paper's local one: velocity fluctuations spread
// from sheared into quiet regions over a cooperativity length xi, as in the nonlocal
// granular-fluidity models (Kamrin & Koval 2012; Bouzid et al. 2013),
//
//   Theta_s - xi^2 d2 Theta_s / dy2 = Theta_s^loc(phi)        (periodic in y)
//
// with Theta_s^loc the local closure's Theta_s at the bin's phi. On the bins (second
// differences, periodic) the operator is circulant; its inverse G is a circular convolution
// whose kernel is computed once per grid and xi. J and mu then follow from this Theta_s through
// the two relations the closure keeps at the bin's phi, F1b and F3 (in logs, at fixed phi:
// d ln J = s d ln Theta_s, d ln mu = (d ln J - d ln Theta_s) / r): F2 is the relation the
// nonlocal equation replaces. xi = 0 is the local closure exactly.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "predict/closure.hpp"
#include "profiles/profiles.hpp"

namespace densus::analysis {

// First row of G = (1 - xi^2 D2)^-1 on n periodic bins of width dy (D2: second differences).
// xi = 0 gives the identity (1, 0, ...). Throws InputError for xi < 0, n = 0 or dy <= 0.
std::vector<double> nonlocal_kernel(std::size_t n, double dy, double xi);

// G f: the circular convolution of f with the kernel.
std::vector<double> nonlocal_apply(const std::vector<double>& kernel, const std::vector<double>& f);

// The local states (J, mu, theta per bin) replaced by the nonlocal ones: theta <- G theta,
// J and mu rescaled through F1b (exponent s) and F3 (exponent r). False where a local theta
// is not positive.
bool nonlocal_states(const std::vector<double>& kernel, double s, double r, std::vector<double>& J,
                     std::vector<double>& mu, std::vector<double>& theta);

// xi that makes G(xi) theta_local closest to theta_measured (least squares in ln Theta_s over
// the bins where theta_local and theta_measured are positive: the same bins at every xi), on
// one or more runs sharing one xi. Each run: its bins'
// local and measured Theta_s and its bin width. The error is the half-width of the interval
// where the summed squared residual rises by one residual variance (bins taken as
// independent), or, with several runs, the larger of that and the spread of the runs' own
// best xi over sqrt(runs).
struct XiRun {
  std::vector<double> theta_local, theta_measured;
  double dy = 1;
};
struct XiFit {
  double xi = 0, error = std::numeric_limits<double>::quiet_NaN();
  double rms = 0, rms_local = 0;  // RMS ln(Theta_s / measured): at xi and at xi = 0
  std::vector<double> per_run;    // each run's own best xi
  std::size_t bins = 0;
};
XiFit fit_cooperativity_length(const std::vector<XiRun>& runs, double xi_max);

// A training run for the fit: the closure's local Theta_s at each measured bin's phi (the
// overlap or centre estimator; 0 at or above the closure's jamming point, where the closure
// has none) and the measured Theta_s.
XiRun xi_training_run(const Closure& cl, const ProfileResult& r, bool overlap);

}  // namespace densus::analysis
