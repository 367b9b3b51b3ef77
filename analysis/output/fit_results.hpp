// Result files of `fit` (and the laws and points that the collapse and prediction files share):
// HDF5 for machines (read back by `plot` and `report`), JSON and text for people. Layouts in
// docs/ANALYSIS.md.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "core/text_io.hpp"
#include "h5/h5.hpp"
#include "laws/fit_laws.hpp"
#include "laws/points.hpp"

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
