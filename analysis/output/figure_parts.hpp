// Pieces the figures of figures.hpp share: number labels, series, error bars of scaled
// quantities, the points grouped by run, and axis ranges.
#pragma once

#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "laws/fit_laws.hpp"
#include "laws/points.hpp"
#include "output/plot_gnuplot.hpp"

namespace densus::analysis::figure_parts {

// v with `digits` significant digits (%g).
std::string fmt(double v, int digits = 3);

PlotSeries series(const std::string& title, std::vector<double> x, std::vector<double> y,
                  SeriesStyle st, int index = 0, std::vector<double> e = {});

// Relative error of a product of powers prod v_k^{e_k} from the values' own errors, taken as
// independent: what the error bar of a scaled quantity (mu/J, J/Theta_s^s, ...) shows.
double rel_err(std::initializer_list<std::array<double, 3>> terms);  // {value, error, power}

// The mean phi of each inhomogeneous set: its phi_bar (equal-volume bins), which names the run
// in the legend. Seeds of one state point get the same phi_bar and share a colour.
std::map<int, double> set_phi_bar(const std::vector<Point>& pts);

// Points as one series per inhomogeneous phi_bar (coloured, keyed "IH, phi_bar = ...") and one
// of the homogeneous points, through f(point) -> {x, y, y error}. The homogeneous series goes
// last so that gnuplot draws it on top: it is the reference the coloured points are read
// against, and drawn first it disappeared under them.
template <class F>
void add_points(Panel& p, const std::vector<Point>& pts, F f) {
  const auto phibar = set_phi_bar(pts);
  // phi_bar rounded to 0.005 (seeds of one state point differ in the fourth digit)
  auto key = [&](int set) { return static_cast<long>(std::lround(phibar.at(set) * 200)); };
  std::map<long, PlotSeries> ih;
  PlotSeries h = series("homogeneous", {}, {}, SeriesStyle::homogeneous);
  h.point_scale = 1.6;  // a few points among hundreds of bins: large enough to find
  for (const auto& q : pts) {
    const auto [x, y, e] = f(q);
    auto& s = q.homogeneous ? h : ih[key(q.set)];
    s.x.push_back(x);
    s.y.push_back(y);
    s.yerr.push_back(std::isfinite(e) ? e : 0.0);
  }
  int k = 0;
  for (auto& [kk, s] : ih) {
    char b[32];
    std::snprintf(b, sizeof b, "IH φ̄ %.3f", static_cast<double>(kk) / 200);
    s.title = b;
    s.style = SeriesStyle::inhomogeneous;
    s.index = k++;
    p.series.push_back(s);
  }
  if (!h.x.empty()) p.series.push_back(h);
}

// Sets the y range of a log panel to the data (points, not curves) padded by a factor 3.
void fit_yrange(Panel& p);

// The law named n, or null.
const LawFit* find_law(const std::vector<LawFit>& v, const std::string& n);

// Smallest and largest finite positive get(point).
std::pair<double, double> positive_range(const std::vector<Point>& pts,
                                         double (*get)(const Point&));

}  // namespace densus::analysis::figure_parts
