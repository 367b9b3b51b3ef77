// What a wall-bounded prediction adds to its result files (prediction_results.hpp): /walls in
// the HDF5 file, the columns u and near_wall in the CSV, the wall lines of the text.
#pragma once

#include <string>
#include <vector>

#include "h5/h5.hpp"
#include "predict/prediction.hpp"

namespace densus::analysis {

void write_walls_h5(const h5::Group& root, const PredictionOutput& p);
// Reads /walls where the file has it (else leaves p.walls off).
void read_walls_h5(const h5::Group& root, PredictionOutput& p);
std::string walls_text(const PredictionOutput& p);
// The CSV columns the walls add: u (with its band where there is one) and near_wall.
void add_wall_columns(const PredictionOutput& p, std::vector<std::string>& names,
                      std::vector<std::vector<double>>& cols);

}  // namespace densus::analysis
