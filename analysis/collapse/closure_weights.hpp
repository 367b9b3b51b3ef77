// Optimised weights that keep the F1b closure invertible.
//
// Why: `collapse` optimises each relation's weight on its own (F2: p, F3: r, F1b: s), but
// `predict` inverts the three relations together, and that inversion needs the condition of
// laws/f1b_invertibility.hpp on every branch of F2. Free optima can violate it (the closure
// then folds or cannot carry the flow) while the collapse hardly constrains r or s. The
// condition is therefore imposed on the weights: among (r, s) that satisfy it, the pair with
// the smallest total increase of the Houdayer-Hartmann quality S over the two free optima (S+1
// is the collapse's own one-sigma criterion, so increases of the two relations add). p is kept
// at its optimum: F2's slopes are fitted with it, and the determinant depends on it only
// through (1 - s + r) ~ r, the weakest lever.
#pragma once

#include <string>
#include <vector>

#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "laws/f1b_invertibility.hpp"
#include "laws/fit_laws.hpp"
#include "laws/points.hpp"

namespace densus::analysis {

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
