// Optimised weights that keep the F1b closure invertible (issue 11 point 3).
//
// Why: `collapse` optimises each relation's weight on its own (F2: p, F3: r, F1b: s), but
// `predict` inverts the three relations together, and that inversion needs a positive
// determinant det_k = p (1 - s) - r q + s r alpha_k on every branch k of F2
// (closure_calibration.hpp). On the reduced-scale study (results/small) the free optima gave
// det_k < 0 on two or three branches in every system (spheres mu_p 0.2: r = 0.25, s = 1.07,
// det = 0.026, -0.054, -0.069), so the F1b closure folded (spheres) or could not carry the
// flow (rods), while the collapse hardly constrains r (S+1 interval [-0.15, 0.74]) or s
// ([0.89, 1.28]). The closure's condition is therefore imposed on the weights: among (r, s)
// that satisfy it, the pair with the smallest total increase of the Houdayer-Hartmann quality
// S over the two free optima (S+1 is the collapse's own one-sigma criterion, so increases of
// the two relations add). p is kept at its optimum: F2's slopes are fitted with it, and the
// determinant depends on it only through (1 - s + r) ~ r, the weakest lever.
//
// The condition is the calibration's (closure_calibration.cpp): every F2 slope lies above
// the slope at which the closure's jamming exponent reaches kMaxJammingExponent, or within
// kMaxSlopeShift prior widths below it, where the calibration holds it at that bound. The
// paper's weights meet it in all three systems of the study (they converge); det_k > 0 alone
// does not suffice with a small r, where the exponent (p - r q) e / det_k exceeds 100.
#pragma once

#include <string>
#include <vector>

#include "collapse.hpp"
#include "fit_laws.hpp"
#include "points.hpp"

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

// Per F2 branch: alpha_k + kMaxSlopeShift sd_k - slope_min (>= 0: the calibrated closure is
// invertible on that branch). Empty when F1b, F2 or F3 is missing; NaN entries where
// f1b_slope_min is NaN.
std::vector<double> f1b_invertibility_margins(const std::vector<LawFit>& laws);
ClosureWeights closure_weights_of(const std::vector<LawFit>& laws);

struct ConstrainedWeights {
  bool checked = false;  // F1b, F2, F3 optimised and fitted
  bool moved = false;    // the free optimum violated the condition; (r, s) moved
  bool feasible = true;  // some (r, s) in the search ranges meets it
  ClosureWeights free, constrained;
  double S_F3_min = 0, S_F1b_min = 0, S_F3 = 0, S_F1b = 0;  // at the free / constrained weights
  bool outside_S1 = false;                  // a constrained weight lies outside its S+1 interval
  std::vector<double> margin_free, margin;  // per F2 branch, as f1b_invertibility_margins
  std::string note;                         // one line for the collapse report
};

// laws_free: the master curves fitted with the free optima (the F2 slopes used are theirs).
ConstrainedWeights constrain_closure_weights(const std::vector<Relation>& rels,
                                             const std::vector<Point>& pts,
                                             const std::vector<OptimumResult>& optima,
                                             const std::vector<LawFit>& laws_free);

}  // namespace densus::analysis
