// When the F1b closure of `predict` is invertible, as a condition on the weights and F2's
// slopes; `collapse` constrains its optimised weights by it (collapse/closure_weights.hpp) and
// the closure's calibration bounds F2's slopes by it (predict/closure_calibration.hpp).
//
// The closure inverts F1b (J/Theta_s^s), F3 (J/(mu^r Theta_s)) and F2 (mu^p Theta_s^q, slope
// alpha_k on branch k) together; that needs a positive determinant
//   det_k = p (1 - s) - r q + s r alpha_k
// on every branch, and near the jamming point J ~ (phi_J - phi)^beta with
// beta = (p - r q) e / det_k (e: F1b's exponent), so det_k > 0 alone does not suffice when it
// is small. The condition: every F2 slope lies above the slope at which beta reaches
// kMaxJammingExponent, or within kMaxSlopeShift prior widths below it, where the calibration
// holds it at that bound.
#pragma once

#include <vector>

#include "laws/fit_laws.hpp"

namespace densus::analysis {

inline constexpr double kMaxJammingExponent = 20;
// An F2 slope is held at the F1b closure's bound by the calibration only if its collapse value
// lies within this many prior widths below it (prior width: max(error, kSlopePriorFloor)).
inline constexpr double kMaxSlopeShift = 3.0;
inline constexpr double kSlopePriorFloor = 0.05;

struct ClosureWeights {
  double p = 0, q = 0, r = 0, s = 0, e = 0;  // F2, F3, F1b weights and F1b's exponent
};
// The F2 slope above which beta = (p - r q) e / det <= max_exponent; NaN where r <= 0, s <= 0
// or r q >= p (no jamming exponent: not an F1b closure the calibration bounds).
double f1b_slope_min(const ClosureWeights& w, double max_exponent = kMaxJammingExponent);
// det_k for slope alpha.
double f1b_determinant(const ClosureWeights& w, double alpha);

// F2's slopes raised by the calibration's reach, alpha_k + kMaxSlopeShift sd_k.
std::vector<double> f2_slope_reach(const LawFit& f2);
// Per F2 branch: alpha_k + kMaxSlopeShift sd_k - slope_min (>= 0: the calibrated closure is
// invertible on that branch). Empty when F1b, F2 or F3 is missing; NaN entries where
// f1b_slope_min is NaN.
std::vector<double> f1b_invertibility_margins(const std::vector<LawFit>& laws);
ClosureWeights closure_weights_of(const std::vector<LawFit>& laws);

}  // namespace densus::analysis
