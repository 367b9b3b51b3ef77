#include "output/figure_parts.hpp"

#include <algorithm>

namespace densus::analysis::figure_parts {

std::string fmt(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

PlotSeries series(const std::string& title, std::vector<double> x, std::vector<double> y,
                  SeriesStyle st, int index, std::vector<double> e) {
  PlotSeries s;
  s.title = title;
  s.x = std::move(x);
  s.y = std::move(y);
  s.yerr = std::move(e);
  s.style = st;
  s.index = index;
  return s;
}

double rel_err(std::initializer_list<std::array<double, 3>> terms) {
  double s2 = 0;
  for (const auto& [v, e, k] : terms) {
    if (!(std::abs(v) > 0) || !std::isfinite(e)) return NAN;
    s2 += std::pow(k * e / v, 2);
  }
  return std::sqrt(s2);
}

std::map<int, double> set_phi_bar(const std::vector<Point>& pts) {
  std::map<int, std::pair<double, int>> acc;
  for (const auto& q : pts)
    if (!q.homogeneous && std::isfinite(q.phi)) {
      acc[q.set].first += q.phi;
      ++acc[q.set].second;
    }
  std::map<int, double> out;
  for (const auto& [set, a] : acc) out[set] = a.first / a.second;
  return out;
}

void fit_yrange(Panel& p) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : p.series) {
    if (s.style == SeriesStyle::fit || s.style == SeriesStyle::prediction) continue;
    for (double y : s.y)
      if (std::isfinite(y) && (!p.logy || y > 0)) {
        lo = std::min(lo, y);
        hi = std::max(hi, y);
      }
  }
  if (!(lo < hi)) return;
  if (p.logy) {
    p.ymin = lo / 3;
    p.ymax = hi * 3;
  } else {
    const double m = 0.08 * (hi - lo);
    p.ymin = lo - m;
    p.ymax = hi + m;
  }
}

const LawFit* find_law(const std::vector<LawFit>& v, const std::string& n) {
  for (const auto& l : v)
    if (l.name == n) return &l;
  return nullptr;
}

std::pair<double, double> positive_range(const std::vector<Point>& pts,
                                         double (*get)(const Point&)) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& p : pts) {
    const double v = get(p);
    if (std::isfinite(v) && v > 0) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return {lo, hi};
}

}  // namespace densus::analysis::figure_parts
