// Start of the steady state of a time series by MSER-m (White 1997; Franklin & White 2008):
// batch the series in means of m samples (m = 5: MSER-5) and choose the truncation d that
// minimises the marginal standard error  MSER(d) = sum_{i>=d} (x_i - mean_d)^2 / (n - d)^2,
// searching d over the first half of the batches only (a minimum in the second half means
// the run is too short to show a steady state, which is reported).
#pragma once

#include <cstddef>
#include <vector>

namespace densus::analysis {

struct SteadyStateResult {
  std::size_t start_index = 0;  // first sample of the steady state
  double start_time = 0;
  bool reliable = true;  // false: the minimum hit the edge of the search range
};

SteadyStateResult mser_start(const std::vector<double>& time, const std::vector<double>& value,
                             std::size_t batch = 5);

}  // namespace densus::analysis
