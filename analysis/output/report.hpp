// One-page Markdown report: runs the figures of every result given and ties them together
// with the fitted numbers.
#pragma once

#include <string>
#include <vector>

namespace densus::analysis {

struct ReportInputs {
  std::string fit, collapse;             // result files; empty: section left out
  std::vector<std::string> predictions;  // predict results, one figure and table row each
  std::vector<std::string> profiles;     // profile files (figures of the first 3)
  std::string output_dir = "report";
  std::string title = "densus analysis report";
};

// Writes <output_dir>/report.md and its figures; returns the report's path.
std::string write_report(const ReportInputs& in);

}  // namespace densus::analysis
