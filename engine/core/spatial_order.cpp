#include "core/spatial_order.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/errors.hpp"

namespace densus {

std::vector<Index> spatial_order(const Particles& p, const RigidBodies& bodies, const Box& box,
                                 double cell) {
  const auto n = static_cast<std::size_t>(p.size());
  if (cell <= 0) {
    double amax = 0;
    for (double a : p.radius) amax = std::max(amax, a);
    cell = 2 * amax;
  }
  require(std::isfinite(cell) && cell > 0, "sort cell width", cell, "finite and > 0");
  const Vec3& L = box.edges();
  int nc[3];
  for (int d = 0; d < 3; ++d) nc[d] = std::max(1, static_cast<int>(std::floor(L[d] / cell)));
  auto key_of = [&](const Vec3& x) {
    int c[3];
    for (int d = 0; d < 3; ++d)
      c[d] = std::clamp(static_cast<int>(std::floor(x[d] / L[d] * nc[d])), 0, nc[d] - 1);
    return (static_cast<std::int64_t>(c[1]) * nc[2] + c[2]) * nc[0] + c[0];
  };
  // One unit per free sphere and per body (at its first member), in the current order.
  struct Unit {
    std::int64_t key;
    Index first, count;
  };
  std::vector<Unit> units;
  units.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t b = p.body.empty() ? -1 : p.body[i];
    if (b < 0) {
      units.push_back({key_of(p.x[i]), static_cast<Index>(i), 1});
    } else if (bodies.first[static_cast<std::size_t>(b)] == static_cast<Index>(i)) {
      units.push_back({key_of(bodies.x[static_cast<std::size_t>(b)]), static_cast<Index>(i),
                       bodies.count[static_cast<std::size_t>(b)]});
    }
  }
  std::stable_sort(units.begin(), units.end(),
                   [](const Unit& a, const Unit& b) { return a.key < b.key; });
  std::vector<Index> order;
  order.reserve(n);
  for (const Unit& u : units)
    for (Index k = 0; k < u.count; ++k) order.push_back(u.first + k);
  if (order.size() != n)
    throw InputError("spatial order: rigid-body members are not contiguous in the particles");
  return order;
}

}  // namespace densus
