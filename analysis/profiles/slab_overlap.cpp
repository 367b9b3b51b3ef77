#include "profiles/slab_overlap.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace densus::analysis {

double sphere_slab_volume(double yc, double r, double y0, double y1) {
  const double lo = std::max(y0 - yc, -r), hi = std::min(y1 - yc, r);
  if (hi <= lo) return 0.0;
  // integral of pi (r^2 - t^2) dt
  auto F = [r](double t) { return r * r * t - t * t * t / 3.0; };
  return std::numbers::pi * (F(hi) - F(lo));
}

void add_sphere_to_bins(double yc, double r, double ly, std::size_t nbins, double scale,
                        std::vector<double>& out) {
  const double w = ly / static_cast<double>(nbins);
  const auto first = static_cast<long>(std::floor((yc - r) / w));
  const auto last = static_cast<long>(std::floor((yc + r) / w));
  const long nb = static_cast<long>(nbins);
  for (long k = first; k <= last; ++k) {
    const double v =
        sphere_slab_volume(yc, r, static_cast<double>(k) * w, static_cast<double>(k + 1) * w);
    const long b = ((k % nb) + nb) % nb;  // periodic image of bin k
    out[static_cast<std::size_t>(b)] += scale * v;
  }
}

}  // namespace densus::analysis
