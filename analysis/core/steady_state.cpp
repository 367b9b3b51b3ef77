#include "core/steady_state.hpp"

#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace densus::analysis {

SteadyStateResult mser_start(const std::vector<double>& time, const std::vector<double>& value,
                             std::size_t batch) {
  if (time.size() != value.size() || time.empty())
    throw InputError("steady-state detection: empty or inconsistent time series");
  if (batch == 0) throw InputError("steady-state detection: batch size must be >= 1");
  const std::size_t nb = value.size() / batch;
  SteadyStateResult r;
  if (nb < 4) {  // too short to say anything: keep everything, flag it
    r.start_time = time.front();
    r.reliable = false;
    return r;
  }
  std::vector<double> b(nb, 0.0);
  for (std::size_t i = 0; i < nb; ++i) {
    for (std::size_t k = 0; k < batch; ++k) b[i] += value[i * batch + k];
    b[i] /= static_cast<double>(batch);
  }
  // Suffix sums give every MSER(d) in O(nb).
  std::vector<double> s1(nb + 1, 0.0), s2(nb + 1, 0.0);
  for (std::size_t i = nb; i-- > 0;) {
    s1[i] = s1[i + 1] + b[i];
    s2[i] = s2[i + 1] + b[i] * b[i];
  }
  double best = std::numeric_limits<double>::infinity();
  std::size_t dbest = 0;
  for (std::size_t d = 0; d <= nb / 2; ++d) {
    const double m = static_cast<double>(nb - d);
    const double ss = s2[d] - s1[d] * s1[d] / m;
    const double mser = ss / (m * m);
    if (mser < best) {
      best = mser;
      dbest = d;
    }
  }
  r.start_index = dbest * batch;
  r.start_time = time[r.start_index];
  r.reliable = dbest < nb / 2;
  return r;
}

}  // namespace densus::analysis
