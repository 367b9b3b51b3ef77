// Scaling relations of SPEC §7 as one-parameter families of collapses, and their quality.
// Each relation has one free weight (F2: p with q = 2 - p, so the overall scale of the
// logarithm, to which every collapse measure is blind, stays fixed; F3: r; F1b: s in
// J/Theta_s^s). The quality is the Houdayer–Hartmann function S (J. Phys. A / PRB 70, 014418
// (2004)): each point is compared with a local linear fit through the nearest neighbours on
// either side from every *other* data set,
//     S = (1/N) sum_i (y_i - Y_i)^2 / (dy_i^2 + dY_i^2) .
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "laws/master_curves.hpp"
#include "laws/points.hpp"

namespace densus::analysis {

// One collapse: transformed coordinates for a weight w.
struct CollapseData {
  std::vector<double> x, y, dy;
  std::vector<int> set;
};

// Houdayer–Hartmann quality of a collapse; `used` receives the number of points compared.
double quality_hh(const CollapseData& d, std::size_t* used = nullptr);

struct Relation {  // a one-parameter family of collapses
  std::string name, weight_name, formula;
  double paper_value = 0, lo = 0, hi = 0;  // paper weight and search range
  std::function<CollapseData(const std::vector<Point>&, double)> transform;
};
std::vector<Relation> relations(const CollapseSpec& spec);

}  // namespace densus::analysis
