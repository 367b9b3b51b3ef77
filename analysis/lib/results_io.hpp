// Result files of `fit`, `collapse` and `predict`: HDF5 for machines (read back by `plot` and
// `report`), JSON and text for people. Layouts in docs/ANALYSIS.md.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/text_io.hpp"
#include "h5/h5.hpp"
#include "laws/fit_laws.hpp"
#include "laws/points.hpp"
#include "predict/closure_check.hpp"

namespace densus::analysis {

// Writes the fitted laws as HDF5 groups /laws/<name> (attrs: formula, parameter values and
// errors, chi2, ...) and the points used as /points/<column>.
void write_points_h5(const std::string& filename, const std::string& kind,
                     const std::vector<Point>& pts, const std::vector<LawFit>& fits);
// Adds or reads law groups under `group` of an open file path.
std::vector<LawFit> read_laws_h5(const std::string& filename, const std::string& group = "laws");
std::vector<Point> read_points_h5(const std::string& filename);
std::string kind_of_result(const std::string& filename);  // root@densus_analysis

void write_laws_group(const h5::Group& root, const std::string& group,
                      const std::vector<LawFit>& fits);
Json laws_json_object(const std::vector<LawFit>& fits);
std::string laws_text(const std::vector<LawFit>& fits);
std::string laws_json(const std::vector<LawFit>& fits, std::size_t n_points, bool weighted);

}  // namespace densus::analysis

#include "collapse/closure_weights.hpp"
#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "laws/master_curves.hpp"

namespace densus::analysis {

struct CollapseOutput {
  std::string system;
  double phi_JH = 0;  // homogeneous jamming point used to split F1a
  std::vector<Point> points;
  std::vector<LawFit> laws_paper;    // master curves with the paper's weights
  std::vector<LawFit> laws_optimum;  // master curves with the optimised weights
  std::vector<OptimumResult> optima;
  // the optimised weights under the F1b closure's invertibility (closure_weights.hpp):
  // laws_optimum uses the constrained weights; laws_optimum_free the free optima, kept only
  // when the constraint moved them (empty otherwise, and in files written before it existed)
  ConstrainedWeights closure_constraint;
  std::vector<LawFit> laws_optimum_free;
  // the momentum balance's l_d of the IH runs (drag_length.hpp), what `predict` uses by
  // default; NaN when no input recorded it (CSV tables, older profile files)
  double drag_length = std::nan("");
  std::string drag_length_source;
};
void write_collapse_h5(const std::string& filename, const CollapseOutput& c);
CollapseOutput read_collapse_h5(const std::string& filename);
std::string collapse_text(const CollapseOutput& c);
std::string collapse_json(const CollapseOutput& c);

}  // namespace densus::analysis

#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"

namespace densus::analysis {

struct PredictionOutput {
  PredictResult result;
  std::string closure, relations_source, weights, flow;
  double phi_bar = 0, kappa = 0;
  bool has_measured = false;
  std::string measured_source;
  std::vector<double> m_y, m_phi, m_J, m_mu, m_theta, m_phi_err, m_J_err, m_mu_err, m_theta_err;
  double rms_phi = 0, rms_J = 0, rms_mu = 0, rms_theta = 0, measured_P = 0;
  double rms_abs_phi = std::nan("");  // RMS of (phi_pred - phi_meas), the issue-11 measure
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
};
void write_prediction_h5(const std::string& filename, const PredictionOutput& p);
PredictionOutput read_prediction_h5(const std::string& filename);
std::string prediction_text(const PredictionOutput& p);

}  // namespace densus::analysis
