// Result files of `predict`: HDF5 for machines (read back by `plot` and `report`), text for
// people. Layouts in docs/ANALYSIS.md.
#pragma once

#include <string>
#include <vector>

#include "predict/prediction.hpp"

namespace densus::analysis {

void write_prediction_h5(const std::string& filename, const PredictionOutput& p);
PredictionOutput read_prediction_h5(const std::string& filename);
std::string prediction_text(const PredictionOutput& p);
// PREFIX.h5, PREFIX.csv (with the bands where they have two draws or more), the closure check
// PREFIX_closure_check.csv and PREFIX.txt; returns the text.
std::string write_prediction_files(const std::string& prefix, const PredictionOutput& p);

}  // namespace densus::analysis
