#include "profiles/line_stress.hpp"

#include <algorithm>
#include <cmath>

#include "profiles/slab_overlap.hpp"

namespace densus::analysis {

std::vector<double> line_split_stress(const std::vector<PairForce>& pairs, const SlabGeometry& g) {
  const std::size_t nb = g.nbins;
  const double w = g.width();
  const long nbl = static_cast<long>(nb);
  std::vector<double> out(nb * 9, 0.0);
  const double inv_v = 1.0 / g.bin_volume();
  for (const auto& p : pairs) {
    double c[9];
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        c[3 * a + b] = -p.r[static_cast<std::size_t>(a)] * p.force[static_cast<std::size_t>(b)];
    const double y0 = wrap_periodic(p.yi, g.ly);
    const double ya = std::min(y0, y0 + p.r[1]), yb = std::max(y0, y0 + p.r[1]);
    const double len = yb - ya;
    auto deposit = [&](long k, double frac) {
      const auto b = static_cast<std::size_t>(((k % nbl) + nbl) % nbl);
      for (int q = 0; q < 9; ++q) out[b * 9 + static_cast<std::size_t>(q)] += frac * c[q] * inv_v;
    };
    if (len <= 0) {  // segment parallel to the bins: all in the bin of y_i
      deposit(static_cast<long>(std::floor(y0 / w)), 1.0);
      continue;
    }
    const auto first = static_cast<long>(std::floor(ya / w));
    const auto last = static_cast<long>(std::floor(yb / w));
    for (long k = first; k <= last; ++k) {
      const double lo = std::max(ya, static_cast<double>(k) * w);
      const double hi = std::min(yb, static_cast<double>(k + 1) * w);
      if (hi > lo) deposit(k, (hi - lo) / len);
    }
  }
  return out;
}

std::vector<double> centre_split_stress(const std::vector<PairForce>& pairs,
                                        const SlabGeometry& g) {
  const std::size_t nb = g.nbins;
  std::vector<double> out(nb * 9, 0.0);
  const double inv_v = 1.0 / g.bin_volume();
  const double w = g.width();
  for (const auto& p : pairs) {
    for (double y : {p.yi, p.yi + p.r[1]}) {
      auto b = static_cast<std::size_t>(std::floor(wrap_periodic(y, g.ly) / w));
      b = std::min(b, nb - 1);
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t c = 0; c < 3; ++c)
          out[b * 9 + 3 * a + c] += -0.5 * p.r[a] * p.force[c] * inv_v;
    }
  }
  return out;
}

std::array<double, 3> plane_stress(const std::vector<PairForce>& pairs, const SlabGeometry& g,
                                   double y) {
  std::array<double, 3> t{0, 0, 0};
  const double area = g.lx * g.lz;
  const double yp = wrap_periodic(y, g.ly);
  for (const auto& p : pairs) {
    if (p.r[1] == 0) continue;
    const double y0 = wrap_periodic(p.yi, g.ly);
    const double ya = std::min(y0, y0 + p.r[1]), yb = std::max(y0, y0 + p.r[1]);
    // the segment may reach past ly or below 0: test the plane and its periodic images
    bool crosses = false;
    for (double shift : {-g.ly, 0.0, g.ly}) {
      const double q = yp + shift;
      if (q > ya && q <= yb) crosses = true;
    }
    if (!crosses) continue;
    const double s = p.r[1] > 0 ? 1.0 : -1.0;
    for (std::size_t b = 0; b < 3; ++b) t[b] += -s * p.force[b] / area;
  }
  return t;
}

}  // namespace densus::analysis
