// Weighted non-linear least squares through GSL's multifit_nlinear (trust-region
// Levenberg–Marquardt, finite-difference Jacobian). The caller supplies residuals already
// divided by their standard errors. Parameter uncertainties are sqrt(diag(cov)) with
// cov = (J^T J)^-1 at the solution, multiplied by chi^2/dof when `scale_by_chi2` (no errors
// known: the scatter itself sets the noise level).
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace densus::analysis {

struct LmProblem {
  std::size_t n_residuals = 0;
  std::vector<double> start;
  // r[0..n_residuals) from parameters p[0..start.size())
  std::function<void(const double* p, double* r)> residuals;
  std::size_t max_iterations = 500;
};

struct LmResult {
  std::vector<double> p, err, cov;  // cov row-major n_p x n_p
  double chi2 = 0, chi2_red = 0;
  std::size_t dof = 0, iterations = 0;
  bool converged = false;
  std::string message;
};

LmResult levmar(const LmProblem& prob, bool scale_by_chi2);

// Turns GSL's abort-on-error handler off (idempotent); every GSL user calls it.
void gsl_quiet();

}  // namespace densus::analysis
