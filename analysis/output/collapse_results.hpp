// Result files of `collapse`: HDF5 for machines (read back by `plot`, `report` and `predict`),
// JSON and text for people. Layouts in docs/ANALYSIS.md.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "collapse/closure_weights.hpp"
#include "collapse/optimiser.hpp"
#include "laws/fit_laws.hpp"
#include "laws/points.hpp"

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
