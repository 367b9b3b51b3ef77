// Optimised weights: for each relation the weight minimising the Houdayer–Hartmann quality S
// (relations.hpp). Uncertainty: the S_min + 1 interval (HH) and a bootstrap over data sets.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "collapse/relations.hpp"
#include "laws/points.hpp"

namespace densus::analysis {

struct OptimumResult {
  std::string relation, weight_name;
  double paper_value = 0, optimum = 0;
  double S_paper = 0, S_min = 0;
  double lo_S1 = 0, hi_S1 = 0;  // S <= S_min + 1 interval
  double bootstrap_sd = 0;      // std. dev. of the optimum over bootstrap replicas
  std::size_t n_used = 0, n_boot = 0;
  std::string bootstrap_method;  // how replicas were drawn, or why there are none
  std::vector<double> scan_w, scan_S;
};

// Grid scan over [lo, hi] then Nelder–Mead (GSL nmsimplex2) refinement; `n_boot` bootstrap
// replicas resample data sets, or with few sets the points within each set (seeded;
// laws/resampling.hpp).
OptimumResult optimise_relation(const Relation& rel, const std::vector<Point>& pts,
                                std::size_t n_boot, unsigned seed = 12345);

}  // namespace densus::analysis
