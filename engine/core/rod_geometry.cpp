#include "core/rod_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"

namespace densus {

RodShape RodShape::preset(double aspect_ratio, double radius) {
  require_positive("radius", radius);
  require(std::isfinite(aspect_ratio) && aspect_ratio >= 1, "aspect_ratio", aspect_ratio,
          ">= 1 (1 is a sphere)");
  // AR = 1 + (n_s - 1) s / (2a) with s = a: n_s = 2 AR - 1.
  const double n = 2 * aspect_ratio - 1;
  const double rounded = std::round(n);
  require(std::abs(n - rounded) < 1e-9 && rounded <= 1000, "aspect_ratio", aspect_ratio,
          "1, 1.5, 2, 2.5, 3, ... (n_s = 2 AR - 1 spheres at spacing a; give n_s and spacing "
          "for other shapes)");
  RodShape s;
  s.n_s = static_cast<int>(rounded);
  s.radius = radius;
  s.spacing = radius;
  return s;
}

void RodShape::validate() const {
  require(n_s >= 1 && n_s <= 1000, "n_s", n_s, "an integer in [1, 1000]");
  require_positive("radius", radius);
  require(std::isfinite(spacing) && spacing > 0 && spacing <= 2 * radius, "spacing", spacing,
          "in (0, 2a]: member spheres must overlap or touch");
}

std::vector<Vec3> RodShape::member_offsets() const {
  std::vector<Vec3> d;
  for (int m = 0; m < n_s; ++m) d.emplace_back((m - 0.5 * (n_s - 1)) * spacing, 0.0, 0.0);
  return d;
}

RodProperties rod_properties(const RodShape& shape, double rho) {
  shape.validate();
  require_positive("rho", rho);
  const double a = shape.radius;
  const auto d = shape.member_offsets();
  // 3-point Gauss-Legendre on [-1, 1]: exact for polynomials of degree <= 5.
  const double gx[3] = {-std::sqrt(0.6), 0.0, std::sqrt(0.6)};
  const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double vol = 0, axial = 0, trans = 0;
  const auto n = d.size();
  for (std::size_t m = 0; m < n; ++m) {
    const double xm = d[m].x();
    // Where sphere m is the nearest centre and the cross-section is non-empty.
    const double lo = m == 0 ? xm - a : std::max(xm - a, 0.5 * (d[m - 1].x() + xm));
    const double hi = m + 1 == n ? xm + a : std::min(xm + a, 0.5 * (xm + d[m + 1].x()));
    if (hi <= lo) continue;
    const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
    for (int k = 0; k < 3; ++k) {
      const double x = mid + half * gx[k];
      const double r2 = a * a - (x - xm) * (x - xm);  // rho(x)^2
      const double w = gw[k] * half;
      vol += w * pi * r2;
      axial += w * 0.5 * pi * r2 * r2;             // disk: (1/2) m rho^2
      trans += w * pi * r2 * (0.25 * r2 + x * x);  // disk: (1/4) m rho^2 + m x^2
    }
  }
  RodProperties p;
  p.volume = vol;
  p.mass = rho * vol;
  p.inertia_axial = rho * axial;
  p.inertia_transverse = rho * trans;
  return p;
}

}  // namespace densus
