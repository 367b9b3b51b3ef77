#include "collapse/relations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

namespace densus::analysis {

// ---- Houdayer–Hartmann quality ------------------------------------------------------------

double quality_hh(const CollapseData& d, std::size_t* used) {
  const std::size_t n = d.x.size();
  std::map<int, std::vector<std::size_t>> sets;  // indices sorted by x per set
  for (std::size_t i = 0; i < n; ++i) sets[d.set[i]].push_back(i);
  for (auto& [s, idx] : sets)
    std::sort(idx.begin(), idx.end(),
              [&](std::size_t a, std::size_t b) { return d.x[a] < d.x[b]; });
  double sum = 0;
  std::size_t cnt = 0;
  std::vector<std::size_t> nb;
  for (std::size_t i = 0; i < n; ++i) {
    nb.clear();
    for (const auto& [s, idx] : sets) {
      if (s == d.set[i] || idx.size() < 1) continue;
      // neighbours of x_i in set s: the last point with x <= x_i and the first with x >= x_i
      auto it = std::lower_bound(idx.begin(), idx.end(), d.x[i],
                                 [&](std::size_t a, double v) { return d.x[a] < v; });
      if (it == idx.end() || it == idx.begin()) {
        if (it != idx.end() && d.x[*it] == d.x[i]) nb.push_back(*it);
        continue;  // x_i outside the range of set s
      }
      nb.push_back(*(it - 1));
      nb.push_back(*it);
    }
    if (nb.size() < 2) continue;
    // weighted straight line through the neighbours, evaluated at x_i
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (auto j : nb) {
      const double w = 1.0 / (d.dy[j] * d.dy[j]);
      sw += w;
      sx += w * d.x[j];
      sy += w * d.y[j];
      sxx += w * d.x[j] * d.x[j];
      sxy += w * d.x[j] * d.y[j];
    }
    const double del = sw * sxx - sx * sx;
    double Y, dY2;
    if (std::abs(del) <= 1e-14 * sw * sxx) {  // all neighbours at one x: weighted mean
      Y = sy / sw;
      dY2 = 1 / sw;
    } else {
      Y = (sxx * sy - sx * sxy) / del + (sw * sxy - sx * sy) / del * d.x[i];
      dY2 = (sxx - 2 * d.x[i] * sx + d.x[i] * d.x[i] * sw) / del;
    }
    const double r = d.y[i] - Y;
    sum += r * r / (d.dy[i] * d.dy[i] + std::max(dY2, 0.0));
    ++cnt;
  }
  if (used) *used = cnt;
  return cnt ? sum / static_cast<double>(cnt) : std::numeric_limits<double>::infinity();
}

// ---- relations ----------------------------------------------------------------------------

namespace {
double rel_err(double e, double v) {
  const double r = e / std::abs(v);
  return std::isfinite(r) && r > 0 ? r : 0.0;
}
// floor on the error of a transformed log value: 1% (keeps S finite for error-free data)
constexpr double kMinLogErr = 1e-2;
}  // namespace

std::vector<Relation> relations(const CollapseSpec& spec) {
  std::vector<Relation> out;
  // initialised, not assigned: GCC 12 warns falsely (-Wrestrict) on assigning these literals
  Relation f2{.name = "F2",
              .weight_name = "p",
              .formula = "mu^p Theta_s^(2-p) = F2(J)",
              .paper_value = spec.f2_p,
              .lo = 0.0,
              .hi = 2.0,
              .transform = {}};
  f2.transform = [](const std::vector<Point>& pts, double p) {
    CollapseData d;
    for (const auto& q : pts) {
      d.x.push_back(std::log(q.J));
      d.y.push_back(p * std::log(q.mu) + (2 - p) * std::log(q.theta));
      const double e =
          std::hypot(p * rel_err(q.mu_err, q.mu), (2 - p) * rel_err(q.theta_err, q.theta));
      d.dy.push_back(std::hypot(e, kMinLogErr));
      d.set.push_back(q.set);
    }
    return d;
  };
  out.push_back(f2);
  Relation f3{.name = "F3",
              .weight_name = "r",
              .formula = "J/(mu^r Theta_s) = F3(phi)",
              .paper_value = spec.f3_r,
              .lo = -0.5,
              .hi = 2.5,
              .transform = {}};
  f3.transform = [](const std::vector<Point>& pts, double r) {
    CollapseData d;
    for (const auto& q : pts) {
      d.x.push_back(q.phi);
      d.y.push_back(std::log(q.J) - r * std::log(q.mu) - std::log(q.theta));
      const double e = std::hypot(rel_err(q.J_err, q.J), std::hypot(r * rel_err(q.mu_err, q.mu),
                                                                    rel_err(q.theta_err, q.theta)));
      d.dy.push_back(std::hypot(e, kMinLogErr));
      d.set.push_back(q.set);
    }
    return d;
  };
  out.push_back(f3);
  Relation f1{.name = "F1b",
              .weight_name = "s",
              .formula = "J/Theta_s^s = F1b(phi)",
              .paper_value = spec.f1b_s,
              .lo = 0.0,
              .hi = 2.0,
              .transform = {}};
  f1.transform = [](const std::vector<Point>& pts, double s) {
    CollapseData d;
    for (const auto& q : pts) {
      d.x.push_back(q.phi);
      d.y.push_back(std::log(q.J) - s * std::log(q.theta));
      const double e = std::hypot(rel_err(q.J_err, q.J), s * rel_err(q.theta_err, q.theta));
      d.dy.push_back(std::hypot(e, kMinLogErr));
      d.set.push_back(q.set);
    }
    return d;
  };
  out.push_back(f1);
  return out;
}

}  // namespace densus::analysis
