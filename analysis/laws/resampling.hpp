// Bootstrap replicas of a point set: the collapse's weight uncertainties and the prediction's
// bands both resample the state points this way.
#pragma once

#include <cstddef>
#include <random>
#include <vector>

#include "laws/points.hpp"

namespace densus::analysis {

// Below this many data sets the bootstrap resamples state points within each set.
inline constexpr std::size_t kMinSetsForSetBootstrap = 5;

// Bootstrap replicas of a point set (seeded by `gen`): whole data sets drawn with replacement
// (a set drawn twice becomes two sets), or points drawn with replacement within each set.
std::vector<Point> resample_sets(const std::vector<Point>& pts, const std::vector<int>& set_ids,
                                 std::mt19937& gen);
std::vector<Point> resample_within_sets(const std::vector<Point>& pts, std::mt19937& gen);

}  // namespace densus::analysis
