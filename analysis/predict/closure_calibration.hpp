// Joint calibration of the master curves that make up the prediction's closure.
//
// Why: the collapse fits each master curve on its own, but the closure inverts three of them
// at once for (J, mu, Theta_s) at given phi, and that inversion is ill-conditioned. With F1b
// (s = 1) and F3, ln mu is the difference of two fitted curves divided by r, and ln J follows
// from F2 through 1/(q - alpha_k), which amplifies the scatter of each master curve about its
// own collapse: the closure's J(phi) can come out flat where the data fall by decades (the
// momentum balance then has no solution), or the F1b closure can have no root at all.
//
// Calibration refits the parameters of the closure's master curves together, so that the
// closure itself reproduces ln J, ln mu and ln Theta_s of the measured points in log space, each
// point weighted as calibration_weighting.hpp says (predict: kDefaultCalibrationWeighting),
// with each collapse fit as a Gaussian prior (value +- max(error, floor)). The prior keeps the
// parameters the collapse constrains near their collapse values and pins the directions it
// leaves degenerate (A0 against A1 when A1 (phi_J - phi)^e << 1 on the data). F3's phi_J^IH is
// kept at or above F1b's (so mu stays finite until J -> 0; the paper has one phi_J^IH for
// both, the limit of this constraint). Jamming points are
// kept above the densest point the relation covers (phi_J = phi_edge + exp(theta)); one the
// collapse cannot place (above 0.74, or an error larger than its distance from the data) starts
// just above the densest IH bin (prior edge + 0.01 +- 0.01), where J -> 0 in the data. The
// functional forms, weights, exponents and F2 breaks are unchanged; a slope the collapse tied
// to its neighbour stays tied.
#pragma once

#include <string>
#include <vector>

#include "laws/f1b_invertibility.hpp"
#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "predict/calibration_weighting.hpp"
#include "predict/predict.hpp"

namespace densus::analysis {

// The weighting `predict` uses by default: the one that predicted held-out runs best
// (docs/predict.md, Calibration weights). The library's default argument stays `bins`, the
// calibration the library tests pin.
inline constexpr CalibrationWeighting kDefaultCalibrationWeighting =
    CalibrationWeighting::with_homogeneous;

struct CalibrationResult {
  CalibrationWeighting weighting = CalibrationWeighting::bins;
  std::vector<LawFit> laws;   // the input laws with calibrated values (and errors)
  ClosureFit before, after;   // RMS of ln(closure/data) over the IH points
  bool largest_root = false;  // root rule chosen on the uncalibrated closure, kept throughout
  std::size_t iterations = 0, n_parameters = 0;
  bool converged = false;
  std::string message;
  // the calibrated parameters in the fit's coordinates (jamming points as ln(phi_J - edge)),
  // their covariance (scaled by chi2/dof: the closure's scatter about the IH points sets the
  // noise) and where each goes; empty when not calibrated
  struct Coord {
    std::size_t law = 0, index = 0;
    bool bounded = false;  // value = edge + exp(q): a jamming point or a bounded F2 slope
    double edge = 0;
    // jamming point mapped as (value of coordinate `above`) + exp(q) (F3's phi_J^IH above
    // F1b's) instead of edge + exp(q); npos: none
    std::size_t above = static_cast<std::size_t>(-1);
  };
  std::vector<Coord> coords;
  std::vector<double> q, cov;  // cov row-major, coords.size() squared
};

// The F1b closure is invertible -- J(phi) single-valued and falling to zero at F1b's jamming
// point -- only where the determinant of its three relations in (ln J, ln mu, ln Theta_s),
//   det_k = p (1 - s) - r q + s r alpha_k     (F1b: J/Theta_s^s, F3: J/(mu^r Theta_s),
//                                              F2: mu^p Theta_s^q with slope alpha_k),
// is positive on every branch k of F2. Where det_k < 0 on a branch J(phi) folds at its break
// (the closure's J has a minimum and cannot go lower); where det_k -> 0+ it plunges: near the
// jamming point J ~ (phi_J - phi)^beta with beta = (p - r q) e / det_k (e: F1b's exponent).
// A slope just above q gives a tiny det_k, a huge beta and a closure J falling by tens of decades
// within the data's phi range, and the calibration could move it to either side of q from one
// mode to the next (a fold on one side). The calibration therefore keeps
// an F2 slope above the value where beta = kMaxJammingExponent (returned here; NaN when the
// relations are missing or r q >= p) where its collapse value lies within 3 prior widths below
// to 1 above it (further below, the data say the closure folds with these weights, and predict
// names the fold; well above, the bound would only distort the covariance of the bands).
// Second, where the calibrated closure's J still rises with phi between the F1b hand-over and
// 0.03 above the densest IH point (by more than 0.1 in ln J between grid neighbours) and no
// slope lies below the coefficient, it is calibrated again with the rises penalised, from the
// first result (closure_calibration.cpp: kMonotoneWeight).
double f1b_closure_slope_min(const std::vector<LawFit>& laws,
                             double max_exponent = kMaxJammingExponent);
// The F1b closure's coefficient p am + q at: the slope where det_k = 0 (no bound on beta).
double f1b_closure_coefficient(const std::vector<LawFit>& laws);

// The calibrated laws with the fit coordinates set to q (q.size() == coords.size()); F2 slopes
// tied to alpha_2 follow it. Used to draw parameter sets from the covariance (bands).
std::vector<LawFit> laws_at(const CalibrationResult& cal, const std::vector<double>& q);

CalibrationResult calibrate_closure(const std::vector<LawFit>& laws, const std::vector<Point>& pts,
                                    System system, ClosureMode mode, double phi_JH,
                                    double blend_width,
                                    CalibrationWeighting weighting = CalibrationWeighting::bins);

}  // namespace densus::analysis
