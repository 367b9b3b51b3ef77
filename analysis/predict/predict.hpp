// Prediction of the steady profiles from the imposed flow (SPEC §8, paper Eqs. 21–22), with
// the closure of closure.hpp.
//
// Momentum balance on nb bins y_l = (l + 1/2) Ly/nb holding phi_l, J_l, mu_l, evaluated at the
// faces y_{l+1/2} between bins (a staggered, compact discretisation: centred differences on
// the bins would decouple odd and even bins and leave a spurious family of solutions).
// Unknowns phi_l, P and the reference particle velocity c (dimensionless):
//   R_l  = U_{l+1/2} eta/(a P) - c - I_{l+1/2} + (2 l_d/(9 phi_{l+1/2})) (mu*_{l+1} - mu*_l)/dy
//   I_{l+1/2} = (dy/a) sum_{k<=l} J*_k                     (particle velocity u' - c)
//   mean(phi) = phi_bar,   sum_l J*_l = 0                   (mass; periodic u)
// with * = times sgn(gammadot_inf(y_l)), phi_{l+1/2} the mean of its two bins, and l_d the
// drag length of the particles (drag_length.hpp: <a^3>/(a^2 <a>) for spheres; 1, one radius a,
// in the paper's Eq. 22). Zero net drag then holds
// identically (it is the phi-weighted sum of the R_l) and is reported as a check.
// phi_l = phi_min + (phi_max - phi_min) / (1 + exp(-z_l)) keeps phi in (phi_min, phi_max); the
// system is solved by GSL's hybrid (Powell dogleg) root finder with a finite-difference Jacobian,
// from uniform phi = phi_bar and P, c matched to the amplitude of U. If that fails, by
// continuation: the stress-gradient term is multiplied by lambda = 0 (a local balance, J* following
// dU/dy) and lambda is raised to 1 in adaptive steps, each solved from the previous solution.
//
// Wall-bounded gap (PredictInput::walls, docs/ANALYSIS.md §5e): the nb bins fill [y_0, y_1]
// without periodicity, dy = (y_1 - y_0)/nb, face k at y_0 + k dy. c is the particle velocity
// at y_0, so u' = c + I. The balance holds at the nb - 1 interior faces; the walls give
//   R_{nb-1} = V_1 eta/(a P) - c - I_{nb-1/2}  (u = V_1 at y_1),  c = V_0 eta/(a P)  (at y_0)
// in place of the wrap-around face and of sum J* = 0: nb + 2 equations for nb + 2 unknowns
// again. sigma_xy = P mu* is not periodic: the wall stresses are outputs.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "predict/closure.hpp"

namespace densus::analysis {

// A wall-bounded gap: u takes the walls' velocities at y0 and y1 (the planes where no slip is
// applied, an input: e.g. the wall planes, or the wall layers' surfaces). off: periodic.
struct WallGap {
  bool on = false;
  double y0 = 0, y1 = 0;           // ends of the binned gap, 0 <= y0 < y1 <= PredictInput::ly
  double v_bottom = 0, v_top = 0;  // the walls' velocities (x), at y0 and y1
  double U_bottom = 0, U_top = 0;  // imposed U_x at y0 and y1 (the drag there: wall stresses)
  // Navier slip length at y0 and y1: u - V = b du/dn, n into the gap (0: no slip)
  double slip_length = 0;
};

struct PredictInput {
  std::vector<double> U;       // imposed U_x at the bin centres
  std::vector<double> U_face;  // U_x at the faces y_{l+1/2}; empty: means of the centres
  std::vector<double> sign;    // sgn(gammadot_inf) per bin; empty: from centred differences of U
  // U_face with walls: the nb - 1 interior faces, then (entry nb - 1) the top wall's velocity
  double ly = 100, phi_bar = 0.55, eta = 1, a = 1, drag_length = 1;  // ly: box height
  WallGap walls;
  std::vector<double> phi_start;  // optional start for phi_l (default: uniform phi_bar)
  double P_start = std::nan(""), c_start = std::nan("");  // with phi_start; NaN: from U
  // cooperativity length of the nonlocal Theta_s (nonlocal.hpp), units of y; 0: local closure.
  // Solved by continuation from the local solution, xi raised in adaptive steps.
  double xi = 0;
  std::size_t max_iterations = 2000;
  double tolerance = 1e-10;  // on max |residual|
};

struct PredictResult {
  std::vector<double> y, U, phi, J, mu, theta, sign;
  double P = 0, c = 0, residual = 0, net_drag = 0;
  std::size_t iterations = 0, restarts = 0, continuation_steps = 0;
  // walls only: the particle velocity u_x at the bin centres, and the shear stresses the
  // suspension exerts on the walls (force/area along x, the engine's wall_stress_* [0]):
  // tau_bottom = sigma_xy(y0), tau_top = -sigma_xy(y1), whose sum is the drag per wall area
  // drag_per_area = int f dy, f = (9 eta phi/(2 a^2 l_d)) (U - u) (NaN without walls)
  std::vector<double> u;
  double wall_stress_bottom = std::nan(""), wall_stress_top = std::nan("");
  double drag_per_area = std::nan("");
};

PredictResult predict_profiles(const PredictInput& in, const Closure& closure);

// The paper's method (Sec. 4): phi(y) = phi_0 + sum_k a_k/((y - y_k)^2 + b_k^2) with a bump at
// each stagnation point y_k of U (periodic images included), phi_0 set by mean(phi) = phi_bar,
// and a_k, b_k, P, c adjusted (Levenberg-Marquardt on the momentum-balance residuals) until the
// balance holds as well as this family allows. `residual` is the max |residual| reached; it
// is a start for predict_profiles (PredictInput::phi_start) or a result in its own right.
struct LorentzianResult {
  std::vector<double> phi;
  double P = 0, c = 0, residual = 0;
  std::size_t iterations = 0;
  bool converged = false;  // residual within 10x the tolerance of predict_profiles
};
LorentzianResult lorentzian_fit(const PredictInput& in, const Closure& cl);

// Forward model for given phi_l (tests, manufactured solutions): returns U at the faces. With
// in.walls on: c is u' at y0 (V_bottom eta/(a P) for no slip there); returns the interior
// faces' U and last (entry nb - 1) u at y1, the top wall's velocity the balance then implies.
std::vector<double> forward_U(const std::vector<double>& phi, const std::vector<double>& sign,
                              double P, double c, const PredictInput& in, const Closure& cl);

// RMS relative error sqrt(mean(((pred - meas)/meas)^2)) over bins where both are finite and
// |meas| > 1e-12 max|meas|.
double rms_relative_error(const std::vector<double>& pred, const std::vector<double>& meas);

}  // namespace densus::analysis
