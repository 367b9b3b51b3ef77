// The prediction of `predict`, step by step: inputs (measured profile, l_d, imposed flow) ->
// closure (as fitted or calibrated) -> solve -> compare with the measured profile -> bands.
// The relations come in already read (output/ reads collapse files; predict/ may not).
#pragma once

#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "laws/fit_laws.hpp"
#include "laws/points.hpp"
#include "predict/calibration_weighting.hpp"
#include "predict/closure.hpp"
#include "predict/prediction.hpp"
#include "profiles/profiles.hpp"

namespace densus::analysis {

// The options of `predict` that the steps read; NaN or 0: from --measured, else the defaults.
struct PredictOptions {
  std::string relations;  // the collapse result's file name, quoted in notes
  std::string weights = "paper", closure = "auto";
  std::string measured, table, phi = "overlap", start = "uniform";
  double kappa = std::nan(""), ly = std::nan(""), phi_bar = std::nan(""),
         drag_length = std::nan("");
  double blend = 0.005;
  std::size_t nbins = 0, bands = 40;
  std::string calibrate = "yes", closure_table;
  std::string calibration_weights = calibration_weighting_name(kDefaultCalibrationWeighting);
  double xi = 0;                    // cooperativity length of the nonlocal Theta_s (0: local)
  std::vector<std::string> xi_fit;  // training IH profiles: xi fitted on them instead
  // wall-bounded gap (pipeline_walls.cpp): the wall planes and velocities (empty: from the
  // measured run's /parameters when it has walls, else periodic), the flow kind (couette,
  // channel; --table for a tabulated U), the channel's centre-line speed, where no slip holds
  // (this far into the gap from each wall plane), the Navier slip length there (0: no slip)
  // and the near-wall band left out of the second set of RMS errors
  std::vector<double> walls, wall_velocity;
  std::string wall_flow;
  double u_max = std::nan(""), no_slip_offset = 0, slip_length = 0, near_wall_width = 2.8;
};

// The master curves of the chosen weights and what the closure needs of the collapse.
struct PredictRelations {
  System sys = System::spheres;
  double phi_JH = 0;
  std::vector<Point> points;
  std::vector<LawFit> laws;
  double drag_length = std::nan("");  // NaN: the collapse recorded none
  std::string drag_length_source;
  std::vector<std::string> notes;  // on the relations, first in the prediction's notes
};

// The whole prediction; warnings go to stderr as they arise.
PredictionOutput run_prediction(const PredictRelations& rel, const PredictOptions& o);

// Where the balance has no solution (`why` says "did not converge") on the default bins,
// whether it has one on bins twice as wide: a line for the refusal, "" when not tried.
std::string coarser_bins_note(const PredictRelations& rel, const PredictOptions& o,
                              const std::string& why);

// Each line on its own, indented, for a message listing several.
std::string indented_lines(const std::vector<std::string>& v);

}  // namespace densus::analysis
