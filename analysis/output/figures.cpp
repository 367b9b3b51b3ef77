#include "output/figures.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <numbers>

#include "core/steady_state.hpp"
#include "core/text_io.hpp"
#include "laws/master_curves.hpp"

namespace densus::analysis {

namespace {

std::string fmt(double v, int digits = 3) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

PlotSeries series(const std::string& title, std::vector<double> x, std::vector<double> y,
                  SeriesStyle st, int index = 0, std::vector<double> e = {}) {
  PlotSeries s;
  s.title = title;
  s.x = std::move(x);
  s.y = std::move(y);
  s.yerr = std::move(e);
  s.style = st;
  s.index = index;
  return s;
}

// Relative error of a product of powers prod v_k^{e_k} from the values' own errors, taken as
// independent: what the error bar of a scaled quantity (mu/J, J/Theta_s^s, ...) shows.
double rel_err(std::initializer_list<std::array<double, 3>> terms) {  // {value, error, power}
  double s2 = 0;
  for (const auto& [v, e, k] : terms) {
    if (!(std::abs(v) > 0) || !std::isfinite(e)) return NAN;
    s2 += std::pow(k * e / v, 2);
  }
  return std::sqrt(s2);
}

// The mean phi of each inhomogeneous set: its phi_bar (equal-volume bins), which names the run
// in the legend. Seeds of one state point get the same phi_bar and share a colour.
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

const LawFit* find(const std::vector<LawFit>& v, const std::string& n) {
  for (const auto& l : v)
    if (l.name == n) return &l;
  return nullptr;
}

std::pair<double, double> range(const std::vector<Point>& pts, double (*get)(const Point&)) {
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

}  // namespace

Figure figure_profiles(const ProfileResult& r, const ProfileRunInfo& info) {
  Figure f;
  f.columns = 3;
  f.panel_width = 3.8;
  f.panel_height = 3.2;
  // the averaging window as strain (the imposed rate, or the largest one, 2 pi kappa / Ly)
  const double ly = r.geometry.ly;
  const double rate = info.homogeneous            ? info.shear_rate
                      : info.flow == "sinusoidal" ? 2 * std::numbers::pi * info.kappa / ly
                                                  : NAN;
  std::string window;
  if (rate > 0 && std::isfinite(rate) && info.t_end > info.t_start)
    window = "strain " + fmt(info.t_start * rate, 2) + "–" + fmt(info.t_end * rate, 2) + ", ";
  // two lines: the source of a seed average names every run and would run off the figure
  f.title = "Profiles of " + info.source + "\n" + info.flow + ", " + window +
            std::to_string(info.n_frames) + " snapshots; simulation units a = η = ρ = 1";
  auto prof = [&](const std::string& t, const std::string& yl, const Column& c, bool logy = false) {
    Panel p;
    p.title = t;
    p.xlabel = "y / a";
    p.ylabel = yl;
    p.logy = logy;
    p.series.push_back(series("", r.y, c.value, SeriesStyle::measured, 0, c.error));
    return p;
  };
  Panel ux = prof("particle velocity", "u_x", r.ux), gd = prof("shear rate", "du_x/dy", r.gammadot);
  // the imposed streaming velocity and its gradient (the paper's Fig. 1b, c): where the
  // particles lag it, the suspension creeps instead of following the imposed flow
  if (info.flow == "sinusoidal" && info.kappa > 0 && ly > 0 && std::isfinite(ly)) {
    const double k = 2 * std::numbers::pi / ly;
    PlotSeries u = series("imposed U∞(y)", {}, {}, SeriesStyle::fit);
    PlotSeries g = series("imposed γ̇∞ = dU∞/dy", {}, {}, SeriesStyle::fit);
    for (double y : linspace(0, ly, 201)) {
      u.x.push_back(y);
      u.y.push_back(info.kappa * std::sin(k * y));
      g.x.push_back(y);
      g.y.push_back(info.kappa * k * std::cos(k * y));
    }
    ux.series.push_back(u);
    gd.series.push_back(g);
    ux.series.front().title = gd.series.front().title = "particles";
  }
  f.panels.push_back(ux);
  f.panels.push_back(gd);
  f.panels.push_back(prof("velocity fluctuation", "δu", r.du));
  {
    Panel p;
    p.title = "pressure and normal stresses";
    p.xlabel = "y / a";
    p.ylabel = "P, -σ_{αα}";
    p.series.push_back(series("P (local)", r.y, r.P_local.value, SeriesStyle::line, 0));
    const char* nm[3] = {"-σxx", "-σyy", "-σzz"};
    for (std::size_t a = 0; a < 3; ++a) {
      std::vector<double> v(r.y.size());
      for (std::size_t b = 0; b < r.y.size(); ++b) v[b] = -r.sigma[9 * b + 4 * a];
      p.series.push_back(series(nm[a], r.y, v, SeriesStyle::line, static_cast<int>(a) + 1));
    }
    f.panels.push_back(p);
  }
  {
    Column sxy;
    for (std::size_t b = 0; b < r.y.size(); ++b) {
      sxy.value.push_back(r.sigma[9 * b + 1]);
      sxy.error.push_back(r.sigma_err[9 * b + 1]);
    }
    f.panels.push_back(prof("shear stress", "σ_{xy}", sxy));
  }
  {
    Panel p;
    p.title = "volume fraction";
    p.xlabel = "y / a";
    p.ylabel = "φ";
    p.series.push_back(series("by centre", r.y, r.phi.value, SeriesStyle::line, 0));
    p.series.push_back(series("slab overlap", r.y, r.phi_overlap.value, SeriesStyle::line, 1));
    f.panels.push_back(p);
  }
  f.panels.push_back(prof("viscous number", "J", r.J, true));
  Column mu = r.mu;
  for (double& m : mu.value) m = std::abs(m);
  f.panels.push_back(prof("friction coefficient", "|μ|", mu));
  f.panels.push_back(prof("suspension temperature", "Θ_s", r.theta, true));
  if (ly > 0 && std::isfinite(ly))
    for (auto& p : f.panels) {
      p.xmin = 0;
      p.xmax = ly;
    }
  return f;
}

Figure figure_laws(const std::vector<Point>& pts, const std::vector<LawFit>& fits) {
  Figure f;
  f.columns = 2;
  f.panel_height = 4.2;  // room for the legend of every run below the panel
  f.title = "Homogeneous laws (lines: fits to the homogeneous points; bars: 1 s.e.)";
  std::vector<Point> hom;
  for (const auto& p : pts)
    if (p.homogeneous) hom.push_back(p);
  const auto& base = hom.size() >= 2 ? hom : pts;  // curves span the fitted (homogeneous) data
  const auto [jlo, jhi] = range(base, [](const Point& p) { return p.J; });
  const auto [tlo, thi] = range(base, [](const Point& p) { return p.theta; });
  const auto Jg = logspace(jlo / 1.5, jhi * 1.5, 200), Tg = logspace(tlo / 1.5, thi * 1.5, 200);
  auto curve = [&](const std::string& name, const std::vector<double>& xs) {
    const LawFit* l = find(fits, name);
    PlotSeries s = series("", {}, {}, SeriesStyle::fit);
    if (!l) return s;
    s.title = "fit: " + l->formula;
    for (double x : xs) {
      s.x.push_back(x);
      s.y.push_back(eval_law(*l, x));
    }
    return s;
  };
  using V3 = std::array<double, 3>;
  Panel a{"(a) μ(J)", "J", "μ", true, false, {}, {}};
  add_points(a, pts, [](const Point& p) { return V3{p.J, p.mu, p.mu_err}; });
  a.series.push_back(curve("mu_J", Jg));
  Panel b{"(b) φ(J)", "J", "φ", true, false, {}, {}};
  add_points(b, pts, [](const Point& p) { return V3{p.J, p.phi, p.phi_err}; });
  b.series.push_back(curve("phi_J", Jg));
  Panel c{"(c) Θ_s(J)", "J", "Θ_s", true, true, {}, {}};
  add_points(c, pts, [](const Point& p) { return V3{p.J, p.theta, p.theta_err}; });
  c.series.push_back(curve("theta_J", Jg));
  Panel d{"(d) φ(Θ_s)", "Θ_s", "φ", true, false, {}, {}};
  add_points(d, pts, [](const Point& p) { return V3{p.theta, p.phi, p.phi_err}; });
  d.series.push_back(curve("phi_Theta", Tg));
  f.panels = {a, b, c, d};
  for (auto& p : f.panels) fit_yrange(p);
  return f;
}

namespace {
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
  return range(sel, [](const Point& p) { return p.phi; });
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
}  // namespace

Figure figure_collapse(const CollapseOutput& c, bool opt) {
  Figure f;
  f.columns = 2;
  f.panel_height = 4.2;  // room for the legend of every run below the panel
  const auto& laws = opt ? c.laws_optimum : c.laws_paper;
  const LawFit* f1b = find(laws, "F1b");
  const LawFit* f2 = find(laws, "F2");
  const LawFit* f3 = find(laws, "F3");
  const double p = f2 ? f2->get("p") : 1.4, q = f2 ? f2->get("q") : 0.6;
  const double r = f3 ? f3->get("r") : 1.1, s = f1b ? f1b->get("s") : 1.0;
  const bool moved = opt && c.closure_constraint.moved;
  f.title =
      std::string("Scaling relations (") + c.system + ", " +
      (opt ? (moved ? "optimised weights, constrained" : "optimised weights") : "paper's weights") +
      "; bars: 1 s.e.)";
  const auto [plo, phi_hi] = range(c.points, [](const Point& pt) { return pt.phi; });
  const auto [jlo, jhi] = range(c.points, [](const Point& pt) { return pt.J; });
  // a master curve over the phi range of its own data (beyond, it is an extrapolation that a
  // fitted jamming point or a large exponent can send anywhere), with its name; a law whose
  // parameters the data do not constrain says so in the legend
  auto curve = [&](const LawFit* l, int idx = 0) {
    PlotSeries sr = series("", {}, {}, SeriesStyle::fit, idx);
    if (!l) return sr;
    const auto bad = unconstrained_parameters(*l, c.points, c.phi_JH);
    std::string names;  // each line reads "<law>: <parameter> = <value> +- <error> <why>"
    for (const auto& b : bad) {
      const std::size_t a = b.find(": "), e = b.find(" = ");
      if (a != std::string::npos && e != std::string::npos && e > a)
        names += (names.empty() ? "" : ", ") + b.substr(a + 2, e - a - 2);
    }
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
  };
  using V3 = std::array<double, 3>;
  if (c.system == "spheres") {
    Panel a{"(a) μ/J = F_{1a}(φ)", "φ", "μ/J", false, true, {}, {}};
    add_points(a, c.points, [](const Point& pt) {
      const double y = pt.mu / pt.J;
      return V3{pt.phi, y,
                std::abs(y) * rel_err({{pt.mu, pt.mu_err, 1.0}, {pt.J, pt.J_err, -1.0}})};
    });
    for (const char* n : {"F1a_H", "F1a_IH"})
      if (const LawFit* l = find(laws, n)) a.series.push_back(curve(l, std::string(n) == "F1a_IH"));
    if (std::isfinite(c.phi_JH)) a.vlines.push_back(c.phi_JH);
    f.panels.push_back(a);
  }
  const std::string ts = power("Θ_s", s);
  Panel b{"J/" + ts + " = F_{1b}(φ)", "φ", "J/" + ts, false, true, {}, {}};
  add_points(b, c.points, [s](const Point& pt) {
    const double y = pt.J / std::pow(pt.theta, s);
    return V3{pt.phi, y,
              std::abs(y) * rel_err({{pt.J, pt.J_err, 1.0}, {pt.theta, pt.theta_err, -s}})};
  });
  if (f1b) b.series.push_back(curve(f1b));
  const std::string f2y = power("μ", p) + " " + power("Θ_s", q);
  Panel d{f2y + " = F_2(J)", "J", f2y, true, true, {}, {}};
  add_points(d, c.points, [p, q](const Point& pt) {
    const double y = std::pow(pt.mu, p) * std::pow(pt.theta, q);
    return V3{pt.J, y, std::abs(y) * rel_err({{pt.mu, pt.mu_err, p}, {pt.theta, pt.theta_err, q}})};
  });
  if (f2) {
    d.series.push_back(curve(f2));
    d.vlines = {f2->get("J_hi"), f2->get("J_lo")};
  }
  const std::string f3y = "J/(" + power("μ", r) + " Θ_s)";
  Panel e{f3y + " = F_3(φ)", "φ", f3y, false, true, {}, {}};
  add_points(e, c.points, [r](const Point& pt) {
    const double y = pt.J / (std::pow(pt.mu, r) * pt.theta);
    return V3{pt.phi, y,
              std::abs(y) * rel_err({{pt.J, pt.J_err, 1.0},
                                     {pt.mu, pt.mu_err, -r},
                                     {pt.theta, pt.theta_err, -1.0}})};
  });
  if (f3) e.series.push_back(curve(f3));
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

Figure figure_prediction(const PredictionOutput& pr) {
  Figure f;
  f.columns = 2;
  const auto& r = pr.result;
  const auto& bd = pr.bands;
  const bool bands = bd.n_ok >= 2 && bd.phi_lo.size() == r.y.size();
  // the pressure is the prediction's one number: in the title, with its band and the measured
  // value (no panel of its own, it does not depend on y)
  std::string P = "P = " + fmt(r.P);
  if (bands && std::isfinite(bd.P_lo) && std::isfinite(bd.P_hi))
    P += " (68 % band " + fmt(bd.P_lo) + "–" + fmt(bd.P_hi) + ")";
  if (pr.has_measured && pr.measured_P > 0)
    P += ", measured " + fmt(pr.measured_P) + " (error " + fmt(100 * (r.P / pr.measured_P - 1), 2) +
         " %)";
  f.title = "Prediction from the imposed flow (" + pr.flow + ", φ̄ = " + fmt(pr.phi_bar) + ")\n" + P;
  auto panel = [&](const std::string& t, const std::string& yl, const std::vector<double>& pred,
                   const std::vector<double>& meas, const std::vector<double>& err, bool logy,
                   const std::string& rms, const std::vector<double>& lo,
                   const std::vector<double>& hi) {
    Panel p;
    p.title = t + (pr.has_measured ? " (" + rms + ")" : "");
    p.xlabel = "y / a";
    p.ylabel = yl;
    p.logy = logy;
    if (pr.has_measured)
      p.series.push_back(series("simulation", pr.m_y, meas, SeriesStyle::measured, 0, err));
    p.series.push_back(series("prediction", r.y, pred, SeriesStyle::prediction));
    if (bands) {  // 68 % band (draws of the relations' parameters)
      p.series.push_back(series("68 % band", r.y, lo, SeriesStyle::band));
      p.series.push_back(series("", r.y, hi, SeriesStyle::band));
    }
    return p;
  };
  auto rel = [](double v) { return "RMS rel. error " + fmt(v, 2); };
  // phi: the absolute RMS, the number the report's tables give (a relative error of phi is
  // small whatever the prediction, phi being of order 0.6 everywhere)
  const std::string phi_rms =
      std::isfinite(pr.rms_abs_phi) ? "RMS error " + fmt(pr.rms_abs_phi, 3) : rel(pr.rms_phi);
  f.panels.push_back(
      panel("(a) φ", "φ", r.phi, pr.m_phi, pr.m_phi_err, false, phi_rms, bd.phi_lo, bd.phi_hi));
  f.panels.push_back(
      panel("(b) J", "J", r.J, pr.m_J, pr.m_J_err, true, rel(pr.rms_J), bd.J_lo, bd.J_hi));
  f.panels.push_back(
      panel("(c) μ", "|μ|", r.mu, pr.m_mu, pr.m_mu_err, false, rel(pr.rms_mu), bd.mu_lo, bd.mu_hi));
  f.panels.push_back(panel("(d) Θ_s", "Θ_s", r.theta, pr.m_theta, pr.m_theta_err, true,
                           rel(pr.rms_theta), bd.theta_lo, bd.theta_hi));
  return f;
}

Figure figure_rheology(const RunReader& run) {
  Figure f;
  f.columns = 2;
  f.panel_width = 4.2;
  f.panel_height = 3.0;
  const auto& prm = run.parameters();
  std::string src = run.filename();
  if (const auto k = src.find_last_of('/'); k != std::string::npos) src = src.substr(k + 1);
  f.title = "Box averages of " + src + " (" + prm.flow() + "; dashed line: steady state starts)";
  // x: strain (the imposed shear rate, or the largest one of an inhomogeneous flow, x time)
  double rate = prm.number(params::find("shear_rate"));
  if (!(rate > 0)) rate = prm.number(params::find("max_shear_rate"));
  const bool by_strain = rate > 0;
  const std::string xlabel = by_strain ? "strain" : "t";
  auto strain_of = [&](const std::vector<double>& t) {
    std::vector<double> x(t);
    if (by_strain)
      for (double& v : x) v *= rate;
    return x;
  };
  // steady state: the later MSER-5 start of P and mu (what `profiles` averages over)
  double t0 = NAN;
  for (const char* n : {"pressure", "mu"}) {
    if (!run.has_observable(n)) continue;
    const Series s = run.observable(n);
    if (s.time.size() < 20) continue;
    const double t = mser_start(s.time, s.value).start_time;
    t0 = std::isfinite(t0) ? std::max(t0, t) : t;
  }
  auto panel = [&](const char* name, const std::string& title, const std::string& yl, bool logy,
                   bool absolute) {
    Panel p;
    p.xlabel = xlabel;
    p.ylabel = yl;
    p.logy = logy;
    p.title = title;
    if (!run.has_observable(name)) {
      p.title += " (not in the run file)";
      p.series.push_back(series("", {}, {}, SeriesStyle::trace));
      return p;
    }
    Series s = run.observable(name);
    if (absolute)
      for (double& v : s.value) v = std::abs(v);
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < s.time.size(); ++i)
      if (std::isfinite(s.value[i]) && (!std::isfinite(t0) || s.time[i] >= t0)) {
        sum += s.value[i];
        ++n;
      }
    if (n > 0) p.title += ": steady mean " + fmt(sum / static_cast<double>(n));
    p.series.push_back(series("", strain_of(s.time), s.value, SeriesStyle::trace, 0));
    if (std::isfinite(t0)) p.vlines.push_back(by_strain ? t0 * rate : t0);
    return p;
  };
  f.panels.push_back(panel("mu", "friction coefficient", "|μ|", false, true));
  f.panels.push_back(panel("viscous_number", "viscous number", "J", false, false));
  f.panels.push_back(panel("pressure", "pressure", "P", false, false));
  f.panels.push_back(panel("contact_number", "contact number", "Z", false, false));
  for (auto& p : f.panels)
    if (!p.series.empty() && !p.series[0].y.empty()) {
      // the start-up transient (mu is large while P is still ~0) would squash the steady part:
      // fit the y range to the samples after the first tenth of the run
      Panel tail = p;
      auto& ts = tail.series[0];
      const std::size_t skip = ts.y.size() / 10;
      ts.x.erase(ts.x.begin(), ts.x.begin() + static_cast<std::ptrdiff_t>(skip));
      ts.y.erase(ts.y.begin(), ts.y.begin() + static_cast<std::ptrdiff_t>(skip));
      fit_yrange(tail);
      // a (nearly) constant series: leave the range to gnuplot, which widens it
      if (tail.ymax - tail.ymin > 1e-6 * std::max(std::abs(tail.ymin), std::abs(tail.ymax))) {
        p.ymin = tail.ymin;
        p.ymax = tail.ymax;
      }
      p.xmin = std::min(0.0, p.series[0].x.front());
      p.xmax = p.series[0].x.back();
    }
  return f;
}

}  // namespace densus::analysis
