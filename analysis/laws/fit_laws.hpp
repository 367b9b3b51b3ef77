// The four homogeneous constitutive laws of SPEC §7 (paper Eqs. 5–8):
//   mu_J:    mu  = mu_J  + A J^alpha
//   phi_J:   phi = phi_J^H - B J^beta
//   theta_J: Theta_s = G J^gamma            (fitted as ln Theta_s = ln G + gamma ln J)
//   phi_T:   phi = phi_J^H - D Theta_s^delta
// Weighted by the effective variance sigma_y^2 + (f'(x) sigma_x)^2 when errors are known;
// otherwise unit weights and covariance scaled by chi^2/dof.
#pragma once

#include <string>
#include <vector>

#include "core/levmar.hpp"
#include "laws/points.hpp"

namespace densus::analysis {

struct LawFit {
  std::string name, formula;
  std::vector<std::string> names;
  std::vector<double> value, error;
  // constants of the law that were not fitted (weights, exponents, breaks), by name
  std::vector<std::string> fixed_names;
  std::vector<double> fixed;
  double chi2 = 0, chi2_red = 0;
  std::size_t n_points = 0, dof = 0;
  bool weighted = false, converged = false;
  std::string message;
  double get(const std::string& n) const;  // fitted parameter or fixed constant by name
};

// y = c + d x^e fitted to (x, y) with errors (sx, sy may be empty: unweighted).
// names: 3 parameter names for (c, sign*d, e); the reported second parameter is sign*d.
LawFit fit_offset_power(const std::vector<double>& x, const std::vector<double>& y,
                        const std::vector<double>& sx, const std::vector<double>& sy, double sign);
// y = G x^g fitted in log space.
LawFit fit_power(const std::vector<double>& x, const std::vector<double>& y,
                 const std::vector<double>& sx, const std::vector<double>& sy);

// All four laws on the homogeneous points (weighted when pts carry errors).
std::vector<LawFit> fit_homogeneous_laws(const std::vector<Point>& pts, bool weighted);

// Evaluates a fitted law at x (by law name).
double eval_law(const LawFit& f, double x);

}  // namespace densus::analysis
