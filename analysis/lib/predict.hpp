// Prediction of the steady profiles from the imposed flow (SPEC §8, paper Eqs. 21–22).
//
// Closure: the master curves make J, mu, Theta_s functions of phi. In logarithms
// (j, m, t) = (ln J, ln mu, ln Theta_s) three of the relations are linear,
//   F1a: m - j = ln F1a(phi)      F1b: j - s t = ln F1b(phi)      F3: j - r m - t = ln F3(phi)
// and F2 is piecewise linear, p m + q t = ln F2(J). With F3 and one of F1a/F1b, m and t are
// linear in j and F2 leaves one piecewise-linear equation for j, solved exactly branch by
// branch. Of several roots the smallest J is taken: with the paper's exponents (alpha_3 < q <
// alpha_1,2) the F1b closure has two roots, and only the lower one goes to J -> 0 at jamming.
// With no root, the J of closest approach (a kink of F2) is used. Modes: f1b (rods; spheres above
// phi_J^H), f1a, or auto = F1a below phi_J^H and F1b above, blended smoothly in log space over
// `blend_width` (spheres).
//
// Momentum balance on nb bins y_l = (l + 1/2) Ly/nb holding phi_l, J_l, mu_l, evaluated at the
// faces y_{l+1/2} between bins (a staggered, compact discretisation: centred differences on
// the bins would decouple odd and even bins and leave a spurious family of solutions).
// Unknowns phi_l, P and the reference particle velocity c (dimensionless):
//   R_l  = U_{l+1/2} eta/(a P) - c - I_{l+1/2} + (2 l_d/(9 phi_{l+1/2})) (mu*_{l+1} - mu*_l)/dy
//   I_{l+1/2} = (dy/a) sum_{k<=l} J*_k                     (particle velocity u' - c)
//   mean(phi) = phi_bar,   sum_l J*_l = 0                   (mass; periodic u)
// with * = times sgn(gammadot_inf(y_l)), phi_{l+1/2} the mean of its two bins, and
// l_d = <a^3>/<a> in units of a (1 for the paper's Eq. 22). Zero net drag then holds
// identically (it is the phi-weighted sum of the R_l) and is reported as a check.
// phi_l = phi_max / (1 + exp(-z_l)) keeps phi in (0, phi_max); the system is solved by GSL's
// hybrid (Powell dogleg) root finder with a finite-difference Jacobian, from uniform
// phi = phi_bar and P, c matched to the amplitude of U. If that fails, by continuation: the
// stress-gradient term is multiplied by lambda = 0 (a local balance, J* following dU/dy) and
// lambda is raised to 1 in adaptive steps, each solved from the previous solution.
#pragma once

#include <string>
#include <vector>

#include "collapse.hpp"
#include "fit_laws.hpp"

namespace densus::analysis {

enum class ClosureMode { automatic, f1a, f1b };

class Closure {
 public:
  Closure(const std::vector<LawFit>& laws, System system, ClosureMode mode, double phi_JH,
          double blend_width = 0.005);
  // J, mu, Theta_s at phi; false when the relations give no finite answer.
  bool eval(double phi, double& J, double& mu, double& theta) const;
  double phi_max() const { return phi_max_; }

 private:
  bool solve(bool use_f1a, double phi, double& j, double& m, double& t) const;
  LawFit f1a_copy_, f1b_, f2_, f3_;
  bool has_f1a_ = false;
  ClosureMode mode_;
  double phi_JH_, width_, phi_max_;
};

struct PredictInput {
  std::vector<double> U;       // imposed U_x at the bin centres
  std::vector<double> U_face;  // U_x at the faces y_{l+1/2}; empty: means of the centres
  std::vector<double> sign;    // sgn(gammadot_inf) per bin; empty: from centred differences of U
  double ly = 100, phi_bar = 0.55, eta = 1, a = 1, drag_length = 1;
  std::size_t max_iterations = 2000;
  double tolerance = 1e-10;  // on max |residual|
};

struct PredictResult {
  std::vector<double> y, U, phi, J, mu, theta, sign;
  double P = 0, c = 0, residual = 0, net_drag = 0;
  std::size_t iterations = 0, restarts = 0, continuation_steps = 0;
};

PredictResult predict_profiles(const PredictInput& in, const Closure& closure);

// Forward model for given phi_l (tests, manufactured solutions): returns U at the faces.
std::vector<double> forward_U(const std::vector<double>& phi, const std::vector<double>& sign,
                              double P, double c, const PredictInput& in, const Closure& cl);

// RMS relative error sqrt(mean(((pred - meas)/meas)^2)) over bins where both are finite and
// |meas| > 1e-12 max|meas|.
double rms_relative_error(const std::vector<double>& pred, const std::vector<double>& meas);

}  // namespace densus::analysis
