// The scaling relations with their master curves (the paper's Figs. 4 and 6) and the collapse
// quality against the free weights.
#include <algorithm>
#include <cmath>

#include "laws/master_curves.hpp"
#include "output/figure_parts.hpp"
#include "output/figures.hpp"

namespace densus::analysis {

using namespace figure_parts;

namespace {

using V3 = std::array<double, 3>;

// "X^{k}", or "X" for k = 1 (a label "J/Θ_s^1" reads as a typo)
std::string power(const std::string& x, double k) {
  return std::abs(k - 1) < 1e-12 ? x : x + "^{" + fmt(k) + "}";
}

// phi range of the points a master curve was fitted to: F1a_H the homogeneous points, F1a_IH
// the inhomogeneous ones below phi_J^H, the others all points.
std::pair<double, double> fitted_phi_range(const std::string& law, const std::vector<Point>& pts,
                                           double phi_JH) {
  std::vector<Point> sel;
  for (const auto& p : pts) {
    const bool use = law == "F1a_H" ? p.homogeneous
                     : law == "F1a_IH"
                         ? !p.homogeneous && (!std::isfinite(phi_JH) || p.phi < phi_JH)
                         : true;
    if (use) sel.push_back(p);
  }
  return positive_range(sel, [](const Point& p) { return p.phi; });
}

// phi axis ticks: a step that gives at most ~6 labels, and the range rounded out to it, so that
// the labels of a narrow panel do not run into each other
void phi_axis(Panel& p, double lo, double hi) {
  if (!(lo < hi)) return;
  const double w = hi - lo;
  const double step = w > 0.3 ? 0.1 : w > 0.12 ? 0.05 : w > 0.05 ? 0.02 : 0.01;
  p.xtics = step;
  p.xmin = std::floor(lo / step + 1e-9) * step;
  p.xmax = std::ceil(hi / step - 1e-9) * step;
}

// The parameters of l the data do not constrain, by name, comma-separated.
std::string unconstrained_names(const LawFit& l, const CollapseOutput& c) {
  const auto bad = unconstrained_parameters(l, c.points, c.phi_JH);
  std::string names;  // each line reads "<law>: <parameter> = <value> +- <error> <why>"
  for (const auto& b : bad) {
    const std::size_t a = b.find(": "), e = b.find(" = ");
    if (a != std::string::npos && e != std::string::npos && e > a)
      names += (names.empty() ? "" : ", ") + b.substr(a + 2, e - a - 2);
  }
  return names;
}

// A master curve over the phi range of its own data (beyond, it is an extrapolation that a
// fitted jamming point or a large exponent can send anywhere), with its name; a law whose
// parameters the data do not constrain says so in the legend. F2 spans the points' J.
PlotSeries master_curve(const CollapseOutput& c, const LawFit* l, double jlo, double jhi,
                        int idx = 0) {
  PlotSeries sr = series("", {}, {}, SeriesStyle::fit, idx);
  if (!l) return sr;
  const std::string names = unconstrained_names(*l, c);
  sr.title = l->name + (names.empty() ? std::string() : " (" + names + " unconstrained)");
  std::vector<double> xs;
  if (l->name == "F2") {
    xs = logspace(jlo, jhi, 200);
  } else {
    auto [lo, hi] = fitted_phi_range(l->name, c.points, c.phi_JH);
    // the curve diverges or vanishes at its jamming point: stop just short of it
    for (std::size_t i = 0; i < l->names.size() && i < l->value.size(); ++i)
      if (l->names[i] == "phi_J" || l->names[i] == "phi_J^IH")
        hi = std::min(hi, l->value[i] - 1e-4);
    if (!(lo < hi)) return sr;
    xs = linspace(lo, hi, 200);
  }
  for (double x : xs) {
    const double y = eval_master(*l, x);
    if (std::isfinite(y)) {
      sr.x.push_back(x);
      sr.y.push_back(y);
    }
  }
  return sr;
}

// The weights of the relations' axes, from the master curves (the paper's where one is absent).
struct RelationWeights {
  double p = 1.4, q = 0.6, r = 1.1, s = 1.0;
};

RelationWeights relation_weights(const std::vector<LawFit>& laws) {
  const LawFit* f1b = find_law(laws, "F1b");
  const LawFit* f2 = find_law(laws, "F2");
  const LawFit* f3 = find_law(laws, "F3");
  RelationWeights w;
  w.p = f2 ? f2->get("p") : 1.4;
  w.q = f2 ? f2->get("q") : 0.6;
  w.r = f3 ? f3->get("r") : 1.1;
  w.s = f1b ? f1b->get("s") : 1.0;
  return w;
}

Panel f1a_panel(const CollapseOutput& c, const std::vector<LawFit>& laws, double jlo, double jhi) {
  Panel a{"(a) μ/J = F_{1a}(φ)", "φ", "μ/J", false, true, {}, {}};
  add_points(a, c.points, [](const Point& pt) {
    const double y = pt.mu / pt.J;
    return V3{pt.phi, y, std::abs(y) * rel_err({{pt.mu, pt.mu_err, 1.0}, {pt.J, pt.J_err, -1.0}})};
  });
  for (const char* n : {"F1a_H", "F1a_IH"})
    if (const LawFit* l = find_law(laws, n))
      a.series.push_back(master_curve(c, l, jlo, jhi, std::string(n) == "F1a_IH"));
  if (std::isfinite(c.phi_JH)) a.vlines.push_back(c.phi_JH);
  return a;
}

Panel f1b_panel(const CollapseOutput& c, const LawFit* f1b, double s, double jlo, double jhi) {
  const std::string ts = power("Θ_s", s);
  Panel b{"J/" + ts + " = F_{1b}(φ)", "φ", "J/" + ts, false, true, {}, {}};
  add_points(b, c.points, [s](const Point& pt) {
    const double y = pt.J / std::pow(pt.theta, s);
    return V3{pt.phi, y,
              std::abs(y) * rel_err({{pt.J, pt.J_err, 1.0}, {pt.theta, pt.theta_err, -s}})};
  });
  if (f1b) b.series.push_back(master_curve(c, f1b, jlo, jhi));
  return b;
}

Panel f2_panel(const CollapseOutput& c, const LawFit* f2, double p, double q, double jlo,
               double jhi) {
  const std::string f2y = power("μ", p) + " " + power("Θ_s", q);
  Panel d{f2y + " = F_2(J)", "J", f2y, true, true, {}, {}};
  add_points(d, c.points, [p, q](const Point& pt) {
    const double y = std::pow(pt.mu, p) * std::pow(pt.theta, q);
    return V3{pt.J, y, std::abs(y) * rel_err({{pt.mu, pt.mu_err, p}, {pt.theta, pt.theta_err, q}})};
  });
  if (f2) {
    d.series.push_back(master_curve(c, f2, jlo, jhi));
    d.vlines = {f2->get("J_hi"), f2->get("J_lo")};
  }
  return d;
}

Panel f3_panel(const CollapseOutput& c, const LawFit* f3, double r, double jlo, double jhi) {
  const std::string f3y = "J/(" + power("μ", r) + " Θ_s)";
  Panel e{f3y + " = F_3(φ)", "φ", f3y, false, true, {}, {}};
  add_points(e, c.points, [r](const Point& pt) {
    const double y = pt.J / (std::pow(pt.mu, r) * pt.theta);
    return V3{pt.phi, y,
              std::abs(y) * rel_err({{pt.J, pt.J_err, 1.0},
                                     {pt.mu, pt.mu_err, -r},
                                     {pt.theta, pt.theta_err, -1.0}})};
  });
  if (f3) e.series.push_back(master_curve(c, f3, jlo, jhi));
  return e;
}

}  // namespace

Figure figure_collapse(const CollapseOutput& c, bool opt) {
  Figure f;
  f.columns = 2;
  f.panel_height = 4.2;  // room for the legend of every run below the panel
  const auto& laws = opt ? c.laws_optimum : c.laws_paper;
  const RelationWeights w = relation_weights(laws);
  const bool moved = opt && c.closure_constraint.moved;
  f.title =
      std::string("Scaling relations (") + c.system + ", " +
      (opt ? (moved ? "optimised weights, constrained" : "optimised weights") : "paper's weights") +
      "; bars: 1 s.e.)";
  const auto [plo, phi_hi] = positive_range(c.points, [](const Point& pt) { return pt.phi; });
  const auto [jlo, jhi] = positive_range(c.points, [](const Point& pt) { return pt.J; });
  if (c.system == "spheres") f.panels.push_back(f1a_panel(c, laws, jlo, jhi));
  Panel b = f1b_panel(c, find_law(laws, "F1b"), w.s, jlo, jhi);
  Panel d = f2_panel(c, find_law(laws, "F2"), w.p, w.q, jlo, jhi);
  Panel e = f3_panel(c, find_law(laws, "F3"), w.r, jlo, jhi);
  const char* tag[4] = {"(a) ", "(b) ", "(c) ", "(d) "};
  std::size_t k = f.panels.size();
  for (Panel* pp : {&b, &d, &e}) {
    pp->title = std::string(tag[k++]) + pp->title;
    f.panels.push_back(*pp);
  }
  // three panels (rods: no F1a) stay in two columns: in one row of three the panels were a
  // squashed strip under their legends
  for (auto& pn : f.panels) {
    fit_yrange(pn);
    if (pn.xlabel == "φ") phi_axis(pn, plo, phi_hi);
  }
  return f;
}

Figure figure_quality(const CollapseOutput& c) {
  Figure f;
  f.columns = static_cast<int>(std::max<std::size_t>(1, c.optima.size()));
  f.panel_width = 4.4;
  f.panel_height = 3.6;
  const auto& k = c.closure_constraint;
  f.title = "Collapse quality S (Houdayer–Hartmann) against the free weight";
  if (k.moved) f.title += " (the predictions use the constrained weights)";
  for (const auto& o : c.optima) {
    Panel p;
    // the weight the optimised master curves and predictions use: the free optimum, or where
    // it would fold the F1b closure, the constrained one
    double used = o.optimum, S_used = o.S_min;
    if (k.moved && o.relation == "F3") {
      used = k.constrained.r;
      S_used = k.S_F3;
    } else if (k.moved && o.relation == "F1b") {
      used = k.constrained.s;
      S_used = k.S_F1b;
    }
    const bool differs = std::abs(used - o.optimum) > 1e-9;
    p.title = o.relation + ": " + o.weight_name + " = " + fmt(used) +
              (differs ? " (constrained; free " + fmt(o.optimum) + ")" : " (optimum)");
    p.xlabel = o.weight_name;
    p.ylabel = "S";
    p.logy = true;
    p.series.push_back(series("S", o.scan_w, o.scan_S, SeriesStyle::line, 0));
    p.series.push_back(series(differs ? "free optimum" : "optimum", {o.optimum}, {o.S_min},
                              SeriesStyle::homogeneous));
    p.series.back().point_scale = 2.2;  // one point each: large enough to find on the curve
    if (differs && S_used > 0) {
      p.series.push_back(
          series("constrained (used)", {used}, {S_used}, SeriesStyle::inhomogeneous, 2));
      p.series.back().point_scale = 2.2;
    }
    p.series.push_back(series("paper (" + fmt(o.paper_value) + ")", {o.paper_value}, {o.S_paper},
                              SeriesStyle::measured));
    p.series.back().point_scale = 2.2;
    p.vlines = {o.lo_S1, o.hi_S1};
    f.panels.push_back(p);
  }
  return f;
}

}  // namespace densus::analysis
