// What one prediction holds: the solution, the measured profile it is compared with, the
// bands and the notes on how it was reached. Filled by pipeline.hpp, written by output/.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "predict/closure_check.hpp"
#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"

namespace densus::analysis {

struct WallReport {
  bool on = false;
  std::string flow, source;  // couette, channel or tabulated; where the geometry came from
  double y_bottom = 0, y_top = 0, no_slip_offset = 0, near_wall_width = 0, slip_length = 0;
  double v_bottom = 0, v_top = 0, u_max = std::nan("");
  std::vector<double> m_u, m_u_err;  // measured u_x at the predicted bins
  std::vector<double> near_wall;     // 1 for a bin within near_wall_width of a wall plane, else 0
  double rms_phi = std::nan(""), rms_J = rms_phi, rms_mu = rms_phi, rms_theta = rms_phi;
  double rms_abs_phi = rms_phi, rms_abs_u = rms_phi, rms_abs_u_all = rms_phi;
  std::size_t n_core = 0;  // bins away from the walls
  // the run's own wall shear stresses (observables/wall_stress_*[0]) averaged over the
  // measured profile's window [t_start, t_end]; NaN where the run file has none. A seed
  // average: the mean over its runs, each over its own window (run_t_start, run_t_end), and
  // [t_start, t_end] spans them.
  std::vector<std::string> run_files;
  std::vector<double> run_t_start, run_t_end;
  double t_start = std::nan(""), t_end = std::nan("");
  double measured_tau_bottom = std::nan(""), measured_tau_top = std::nan("");
};

struct PredictionOutput {
  PredictResult result;
  std::string closure, relations_source, weights, flow;
  double phi_bar = 0, kappa = 0;
  bool has_measured = false;
  std::string measured_source;
  std::vector<double> m_y, m_phi, m_J, m_mu, m_theta, m_phi_err, m_J_err, m_mu_err, m_theta_err;
  double rms_phi = 0, rms_J = 0, rms_mu = 0, rms_theta = 0, measured_P = 0;
  double rms_abs_phi = std::nan("");  // RMS of (phi_pred - phi_meas)
  PredictBands bands;                 // 68 % bands from bootstrap replicas of the relations
  std::string start = "uniform";      // start of the solver: uniform or lorentzian
  // how well the closure reproduces the IH points it was built from: RMS of ln(J_cl/J) over n
  double closure_rms_lnJ = std::nan("");
  std::size_t closure_n = 0;
  std::string root_rule;  // smallest or largest root of the F2 equation
  // l_d of the balance and where it came from (--drag-length, the relations, --measured)
  double drag_length = 1;
  std::string drag_length_source;
  // calibration of the closure (closure_calibration.hpp) and warnings, one line each
  std::vector<std::string> notes;
  // how the calibration weighed the points ("" when not calibrated), and the closure against
  // the measured points per phi interval (closure_check.hpp), /closure_check in the file
  std::string calibration_weights;
  std::vector<IntervalCheck> closure_check;
  // the closure's master curves after calibration, values and one-sd errors from its
  // covariance (CalibrationResult::laws); empty when not calibrated, and in files written
  // before they were recorded. /calibrated_laws in the file, one line per law in the text.
  std::vector<LawFit> calibrated_laws;
  // Theta_s closure: local (xi = 0) or nonlocal with cooperativity length xi (nonlocal.hpp),
  // and where xi came from (--xi, or the fit on the training runs with its error)
  double xi = 0;
  std::string xi_source;
  // wall-bounded gap (off: periodic): the walls and where their velocities hold, the
  // measured particle velocity, the bins within near_wall_width of a wall plane, and the RMS
  // errors without them (the ones above are over all bins)
  WallReport walls;
};

}  // namespace densus::analysis
