#include "output/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// Points grouped as "homogeneous" + one series per inhomogeneous set, through f(point) -> (x, y).
template <class F>
void add_points(Panel& p, const std::vector<Point>& pts, F f) {
  std::map<int, PlotSeries> ih;
  PlotSeries h = series("homogeneous", {}, {}, SeriesStyle::homogeneous);
  for (const auto& q : pts) {
    const auto [x, y] = f(q);
    if (q.homogeneous) {
      h.x.push_back(x);
      h.y.push_back(y);
    } else {
      auto& s = ih[q.set];
      s.x.push_back(x);
      s.y.push_back(y);
    }
  }
  if (!h.x.empty()) p.series.push_back(h);
  int k = 0;
  for (auto& [set, s] : ih) {
    s.title = k == 0 ? "inhomogeneous (one colour per run)" : "";
    s.style = SeriesStyle::inhomogeneous;
    s.index = k++;
    p.series.push_back(s);
  }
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
  const double rate = info.homogeneous          ? info.shear_rate
                      : info.flow == "sinusoidal" ? 2 * std::numbers::pi * info.kappa / ly
                                                  : NAN;
  std::string window;
  if (rate > 0 && std::isfinite(rate) && info.t_end > info.t_start)
    window = "strain " + fmt(info.t_start * rate, 2) + "–" + fmt(info.t_end * rate, 2) + ", ";
  f.title = "Profiles of " + info.source + " (" + info.flow + ", " + window +
            std::to_string(info.n_frames) + " snapshots)";
  auto prof = [&](const std::string& t, const std::string& yl, const Column& c, bool logy = false) {
    Panel p;
    p.title = t;
    p.xlabel = "y / a";
    p.ylabel = yl;
    p.logy = logy;
    p.series.push_back(series("", r.y, c.value, SeriesStyle::measured, 0, c.error));
    return p;
  };
  f.panels.push_back(prof("particle velocity", "u_x", r.ux));
  f.panels.push_back(prof("shear rate", "du_x/dy", r.gammadot));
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
  f.title = "Homogeneous laws (lines: fits to the homogeneous points)";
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
  Panel a{"(a) μ(J)", "J", "μ", true, false, {}, {}};
  add_points(a, pts, [](const Point& p) { return std::pair{p.J, p.mu}; });
  a.series.push_back(curve("mu_J", Jg));
  Panel b{"(b) φ(J)", "J", "φ", true, false, {}, {}};
  add_points(b, pts, [](const Point& p) { return std::pair{p.J, p.phi}; });
  b.series.push_back(curve("phi_J", Jg));
  Panel c{"(c) Θ_s(J)", "J", "Θ_s", true, true, {}, {}};
  add_points(c, pts, [](const Point& p) { return std::pair{p.J, p.theta}; });
  c.series.push_back(curve("theta_J", Jg));
  Panel d{"(d) φ(Θ_s)", "Θ_s", "φ", true, false, {}, {}};
  add_points(d, pts, [](const Point& p) { return std::pair{p.theta, p.phi}; });
  d.series.push_back(curve("phi_Theta", Tg));
  f.panels = {a, b, c, d};
  for (auto& p : f.panels) fit_yrange(p);
  return f;
}

Figure figure_collapse(const CollapseOutput& c, bool opt) {
  Figure f;
  f.columns = 2;
  const auto& laws = opt ? c.laws_optimum : c.laws_paper;
  const LawFit* f1b = find(laws, "F1b");
  const LawFit* f2 = find(laws, "F2");
  const LawFit* f3 = find(laws, "F3");
  const double p = f2 ? f2->get("p") : 1.4, q = f2 ? f2->get("q") : 0.6;
  const double r = f3 ? f3->get("r") : 1.1, s = f1b ? f1b->get("s") : 1.0;
  f.title = std::string("Scaling relations (") + c.system + ", " + (opt ? "optimised" : "paper's") +
            " weights)";
  const auto [plo, phi_hi] = range(c.points, [](const Point& pt) { return pt.phi; });
  const auto [jlo, jhi] = range(c.points, [](const Point& pt) { return pt.J; });
  auto curve = [](const LawFit* l, const std::vector<double>& xs, int idx = 0) {
    PlotSeries sr = series("", {}, {}, SeriesStyle::fit, idx);
    if (!l) return sr;
    sr.title = l->name;
    for (double x : xs) {
      const double y = eval_master(*l, x);
      if (std::isfinite(y)) {
        sr.x.push_back(x);
        sr.y.push_back(y);
      }
    }
    return sr;
  };
  if (c.system == "spheres") {
    Panel a{"(a) μ/J = F_{1a}(φ)", "φ", "μ/J", false, true, {}, {}};
    add_points(a, c.points, [](const Point& pt) { return std::pair{pt.phi, pt.mu / pt.J}; });
    for (const char* n : {"F1a_H", "F1a_IH"}) {
      const LawFit* l = find(laws, n);
      if (!l) continue;
      const double top = std::min(phi_hi, l->value[2]) - 1e-4;
      a.series.push_back(curve(l, linspace(plo, top, 200), std::string(n) == "F1a_IH" ? 1 : 0));
    }
    if (std::isfinite(c.phi_JH)) a.vlines.push_back(c.phi_JH);
    f.panels.push_back(a);
  }
  Panel b{"J/Θ_s^{" + fmt(s) + "} = F_{1b}(φ)", "φ", "J/Θ_s^{" + fmt(s) + "}", false, true, {}, {}};
  add_points(b, c.points, [s](const Point& pt) {
    return std::pair{pt.phi, pt.J / std::pow(pt.theta, s)};
  });
  if (f1b) b.series.push_back(curve(f1b, linspace(plo, std::min(phi_hi, f1b->value[2]), 200)));
  Panel d{"μ^{" + fmt(p) + "} Θ_s^{" + fmt(q) + "} = F_2(J)",
          "J",
          "μ^{" + fmt(p) + "} Θ_s^{" + fmt(q) + "}",
          true,
          true,
          {},
          {}};
  add_points(d, c.points, [p, q](const Point& pt) {
    return std::pair{pt.J, std::pow(pt.mu, p) * std::pow(pt.theta, q)};
  });
  if (f2) {
    d.series.push_back(curve(f2, logspace(jlo, jhi, 200)));
    d.vlines = {f2->get("J_hi"), f2->get("J_lo")};
  }
  Panel e{"J/(μ^{" + fmt(r) + "} Θ_s) = F_3(φ)",
          "φ",
          "J/(μ^{" + fmt(r) + "} Θ_s)",
          false,
          true,
          {},
          {}};
  add_points(e, c.points, [r](const Point& pt) {
    return std::pair{pt.phi, pt.J / (std::pow(pt.mu, r) * pt.theta)};
  });
  if (f3) e.series.push_back(curve(f3, linspace(plo, std::min(phi_hi, f3->value[2]), 200)));
  const char* tag[4] = {"(a) ", "(b) ", "(c) ", "(d) "};
  std::size_t k = f.panels.size();
  for (Panel* pp : {&b, &d, &e}) {
    pp->title = std::string(tag[k++]) + pp->title;
    f.panels.push_back(*pp);
  }
  if (f.panels.size() == 3) f.columns = 3;
  for (auto& pn : f.panels) fit_yrange(pn);
  return f;
}

Figure figure_quality(const CollapseOutput& c) {
  Figure f;
  f.columns = static_cast<int>(std::max<std::size_t>(1, c.optima.size()));
  f.panel_width = 3.6;
  f.title = "Collapse quality S (Houdayer–Hartmann) against the free weight";
  for (const auto& o : c.optima) {
    Panel p;
    p.title = o.relation + ": optimum " + o.weight_name + " = " + fmt(o.optimum) + ", paper " +
              fmt(o.paper_value);
    p.xlabel = o.weight_name;
    p.ylabel = "S";
    p.logy = true;
    p.series.push_back(series("S", o.scan_w, o.scan_S, SeriesStyle::line, 0));
    p.series.push_back(series("optimum", {o.optimum}, {o.S_min}, SeriesStyle::homogeneous));
    p.series.push_back(series("paper", {o.paper_value}, {o.S_paper}, SeriesStyle::measured));
    p.vlines = {o.lo_S1, o.hi_S1};
    f.panels.push_back(p);
  }
  return f;
}

Figure figure_prediction(const PredictionOutput& pr) {
  Figure f;
  f.columns = 2;
  const auto& r = pr.result;
  f.title = "Prediction from the imposed flow (" + pr.flow + ", φ̄ = " + fmt(pr.phi_bar) + ")";
  const auto& bd = pr.bands;
  const bool bands = bd.n_ok >= 2 && bd.phi_lo.size() == r.y.size();
  auto panel = [&](const std::string& t, const std::string& yl, const std::vector<double>& pred,
                   const std::vector<double>& meas, const std::vector<double>& err, bool logy,
                   double rms, const std::vector<double>& lo, const std::vector<double>& hi,
                   const char* kind = "rel.") {
    Panel p;
    p.title =
        t + (pr.has_measured ? " (RMS " + std::string(kind) + " error " + fmt(rms, 2) + ")" : "");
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
  // phi varies by a few per cent across a run: its relative error says little, the absolute does
  f.panels.push_back(panel("(a) φ", "φ", r.phi, pr.m_phi, pr.m_phi_err, false, pr.rms_abs_phi,
                           bd.phi_lo, bd.phi_hi, "abs."));
  f.panels.push_back(
      panel("(b) J", "J", r.J, pr.m_J, pr.m_J_err, true, pr.rms_J, bd.J_lo, bd.J_hi));
  f.panels.push_back(
      panel("(c) μ", "|μ|", r.mu, pr.m_mu, pr.m_mu_err, false, pr.rms_mu, bd.mu_lo, bd.mu_hi));
  f.panels.push_back(panel("(d) Θ_s", "Θ_s", r.theta, pr.m_theta, pr.m_theta_err, true,
                           pr.rms_theta, bd.theta_lo, bd.theta_hi));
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
  double rate = prm.number("shear_rate", NAN);
  if (!(rate > 0)) rate = prm.number("max_shear_rate", NAN);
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
