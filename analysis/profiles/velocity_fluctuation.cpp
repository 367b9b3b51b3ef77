#include "profiles/velocity_fluctuation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/error.hpp"

namespace densus::analysis {

std::vector<double> velocity_fluctuation(const std::vector<double>& y,
                                         const std::vector<double>& uy,
                                         const std::vector<double>& uz, double ly, double delta,
                                         std::size_t* alone) {
  const std::size_t n = y.size();
  if (uy.size() != n || uz.size() != n)
    throw InputError("velocity_fluctuation: y, uy, uz of different lengths");
  require(delta > 0 && 2 * delta < ly, "delta", delta, "0 < delta < Ly/2");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> yw(n);
  for (std::size_t i = 0; i < n; ++i) {
    double w = std::fmod(y[i], ly);
    yw[i] = w < 0 ? w + ly : w;
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return yw[a] < yw[b]; });
  // extended list: [sorted - ly, sorted, sorted + ly]
  std::vector<double> ys(3 * n), py(3 * n + 1, 0.0), pz(3 * n + 1, 0.0);
  for (std::size_t c = 0; c < 3; ++c)
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = order[k];
      const std::size_t e = c * n + k;
      ys[e] = yw[i] + (static_cast<double>(c) - 1.0) * ly;
      py[e + 1] = py[e] + uy[i];
      pz[e + 1] = pz[e] + uz[i];
    }
  std::vector<double> du(n);
  if (alone) *alone = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = order[k];
    const double yc = yw[i];
    const auto lo =
        static_cast<std::size_t>(std::lower_bound(ys.begin(), ys.end(), yc - delta) - ys.begin());
    const auto hi =
        static_cast<std::size_t>(std::upper_bound(ys.begin(), ys.end(), yc + delta) - ys.begin());
    const double cnt = static_cast<double>(hi - lo);  // >= 1: contains i itself
    if (alone && hi - lo == 1) ++*alone;
    const double my = (py[hi] - py[lo]) / cnt, mz = (pz[hi] - pz[lo]) / cnt;
    du[i] = std::hypot(uy[i] - my, uz[i] - mz);
  }
  return du;
}

}  // namespace densus::analysis
