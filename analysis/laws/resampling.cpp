#include "laws/resampling.hpp"

#include <map>
#include <random>
#include <vector>

namespace densus::analysis {

std::vector<Point> resample_sets(const std::vector<Point>& pts, const std::vector<int>& set_ids,
                                 std::mt19937& gen) {
  std::uniform_int_distribution<std::size_t> pick(0, set_ids.size() - 1);
  std::vector<Point> sample;
  for (std::size_t k = 0; k < set_ids.size(); ++k) {
    const int s = set_ids[pick(gen)];
    for (auto p : pts)
      if (p.set == s) {
        p.set = static_cast<int>(k);  // a set drawn twice counts as two sets
        sample.push_back(p);
      }
  }
  return sample;
}

std::vector<Point> resample_within_sets(const std::vector<Point>& pts, std::mt19937& gen) {
  std::map<int, std::vector<std::size_t>> by_set;
  for (std::size_t i = 0; i < pts.size(); ++i) by_set[pts[i].set].push_back(i);
  std::vector<Point> sample;
  sample.reserve(pts.size());
  for (const auto& [s, idx] : by_set) {
    std::uniform_int_distribution<std::size_t> pick(0, idx.size() - 1);
    for (std::size_t k = 0; k < idx.size(); ++k) sample.push_back(pts[idx[pick(gen)]]);
  }
  return sample;
}

}  // namespace densus::analysis
