#include "profile/slab_bins.hpp"

#include <algorithm>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace densus::profile {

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

std::vector<double> velocity_fluctuation(const std::vector<double>& y,
                                         const std::vector<double>& uy,
                                         const std::vector<double>& uz, double ly, double delta,
                                         std::size_t* alone) {
  const std::size_t n = y.size();
  if (uy.size() != n || uz.size() != n)
    throw std::invalid_argument("velocity_fluctuation: y, uy, uz of different lengths");
  if (!(delta > 0 && 2 * delta < ly))
    throw std::invalid_argument("delta = " + std::to_string(delta) +
                                " is out of range; allowed: 0 < delta < Ly/2");
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> yw(n);
  for (std::size_t i = 0; i < n; ++i) yw[i] = wrap_periodic(y[i], ly);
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

double lens_volume(double r1, double r2, double d) {
  if (d >= r1 + r2) return 0.0;
  const double rmin = std::min(r1, r2);
  if (d <= std::abs(r1 - r2)) return 4.0 / 3.0 * std::numbers::pi * rmin * rmin * rmin;
  const double s = r1 + r2 - d;
  return std::numbers::pi * s * s * (d * d + 2 * d * (r1 + r2) - 3 * (r1 - r2) * (r1 - r2)) /
         (12 * d);
}

double rod_union_volume(const std::vector<double>& r,
                        const std::function<double(std::size_t, std::size_t)>& d) {
  double volume = 0;
  for (std::size_t x = 0; x < r.size(); ++x) {
    volume += 4.0 / 3.0 * std::numbers::pi * r[x] * r[x] * r[x];
    for (std::size_t z = x + 1; z < r.size(); ++z) volume -= lens_volume(r[x], r[z], d(x, z));
  }
  return volume;
}

std::vector<double> rod_union_volumes(const std::vector<double>& position,
                                      const std::vector<double>& radius,
                                      const std::vector<std::int32_t>& body, std::size_t n_bodies,
                                      const std::array<double, 3>& box,
                                      std::vector<std::size_t>& members_per_body) {
  std::vector<double> volume(n_bodies, 0.0);
  members_per_body.assign(n_bodies, 0);
  std::vector<std::vector<std::size_t>> list(n_bodies);
  for (std::size_t i = 0; i < radius.size(); ++i)
    if (body[i] >= 0) list[static_cast<std::size_t>(body[i])].push_back(i);
  std::vector<double> r;
  for (std::size_t b = 0; b < n_bodies; ++b) {
    const auto& m = list[b];
    members_per_body[b] = m.size();
    r.clear();
    for (const std::size_t i : m) r.push_back(radius[i]);
    volume[b] = rod_union_volume(r, [&](std::size_t x, std::size_t z) {
      double d2 = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        double d = position[3 * m[z] + c] - position[3 * m[x] + c];
        d -= box[c] * std::round(d / box[c]);
        d2 += d * d;
      }
      return std::sqrt(d2);
    });
  }
  return volume;
}

double migration_amplitude(const std::vector<double>& sphere_y, const std::vector<double>& radius,
                           double ly) {
  const std::size_t ns = std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(ly / 4)));
  std::vector<double> c(ns, 0.0);
  double total = 0;
  for (std::size_t i = 0; i < sphere_y.size(); ++i) {
    auto s = static_cast<std::size_t>(
        std::floor(wrap_periodic(sphere_y[i], ly) / ly * static_cast<double>(ns)));
    s = std::min(s, ns - 1);
    const double v = radius[i] * radius[i] * radius[i];
    c[s] += v;
    total += v;
  }
  const double mean = total / static_cast<double>(ns);
  double ss = 0;
  for (double x : c) ss += (x - mean) * (x - mean);
  return mean > 0 ? std::sqrt(ss / static_cast<double>(ns)) / mean : 0.0;
}

}  // namespace densus::profile
