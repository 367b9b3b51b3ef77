// The input and comparison steps of the prediction (pipeline.hpp), and the state the steps
// pass on: kept apart from the closure and solve steps in pipeline.cpp.
#pragma once

#include <cmath>
#include <cstddef>

#include "predict/pipeline.hpp"
#include "predict/predict.hpp"
#include "predict/prediction.hpp"
#include "profiles/profiles.hpp"

namespace densus::analysis {

// One prediction between its steps. quiet: a probe, which prints no warnings.
struct PredictionRun {
  PredictionOutput out;
  PredictInput in;
  ProfileResult meas;
  double ly = std::nan(""), kappa = std::nan(""), phi_bar = std::nan("");
  std::size_t nb = 0;
  bool quiet = false;
};

// Step 1 with walls (pipeline_walls.cpp): the gap's geometry from the options, else from the
// run file of --measured when its /parameters has walls; true when wall-bounded. Fills
// r.out.walls' geometry, r.ly (box) and, from the run, r.phi_bar (its phi_gap) if unset.
bool wall_geometry(const PredictOptions& o, const ProfileRunInfo* measured, PredictionRun& r);
// The bins across the gap and U, the walls' velocities and U at the no-slip planes into r.in.
void wall_flow(const PredictOptions& o, PredictionRun& r);
// The measured P of a wall-bounded run: the mean local P of the bins farther than the
// near-wall width from the wall planes (the whole-box P holds the wall pairs and the wall
// layers' volume); the whole-box P where no bin is.
double gap_pressure(const ProfileResult& meas, const WallReport& w);
// Step 4 with walls: the measured profile interpolated at the predicted bins, the RMS errors
// over all bins and without the near-wall ones.
void compare_with_measured_walls(const PredictOptions& o, PredictionRun& r);

// Step 1: what the balance is solved for (bins, phi_bar, l_d, U) and what it is compared with.
PredictionRun prepare_inputs(const PredictRelations& rel, const PredictOptions& o, bool quiet);

// Step 4: on coarser bins (--nbins dividing the measured number) against the measured profile
// averaged over groups of neighbouring bins.
void compare_with_measured(const PredictOptions& o, PredictionRun& r);

}  // namespace densus::analysis
