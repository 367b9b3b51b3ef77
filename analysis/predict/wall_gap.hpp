// The wall-bounded gap of the momentum balance (predict.hpp, docs/ANALYSIS.md §5e): the checks
// on its geometry, the input the solver works on, and what only walls have: the particle
// velocity, the wall shear stresses and the drag per wall area. Internal to predict/.
#pragma once

#include "predict/balance_system.hpp"
#include "predict/predict.hpp"

namespace densus::analysis {

// Throws InputError naming the parameter where the gap is not 0 <= y0 < y1 <= Ly, a velocity
// is not finite, or fewer than 4 bins span the gap.
void check_wall_gap(const PredictInput& in);

// What the solver works on: with walls, a copy whose ly is the gap's width (dy = ly/nb on
// every path of the solver); without, `in` itself.
PredictInput solver_input(const PredictInput& in);

// Bin centres: (l + 1/2) dy, from y0 with walls.
std::vector<double> bin_centres(const PredictInput& in, std::size_t n);

// Fills out.u, the wall stresses and drag_per_area from the solution (bins' phi, mu* in out,
// P and c): the stress of the bins next to the walls carried to y0 and y1 by the drag of
// the half bin between (its mean from the drag at the wall and at the first interior face).
void add_wall_outputs(const BalanceSystem& sys, const PredictInput& in, PredictResult& out);

}  // namespace densus::analysis
