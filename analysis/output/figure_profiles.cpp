// The profiles of one run (the paper's Figs. 1-2) and its box averages against strain.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/steady_state.hpp"
#include "core/text_io.hpp"
#include "output/figure_parts.hpp"
#include "output/figures.hpp"

namespace densus::analysis {

using namespace figure_parts;

namespace {

// Two lines: the source of a seed average names every run and would run off the figure. The
// averaging window as strain (the imposed rate, or the largest one, 2 pi kappa / Ly).
std::string profiles_title(const ProfileResult& r, const ProfileRunInfo& info) {
  const double ly = r.geometry.ly;
  const double rate = info.homogeneous            ? info.shear_rate
                      : info.flow == "sinusoidal" ? 2 * std::numbers::pi * info.kappa / ly
                                                  : NAN;
  std::string window;
  if (rate > 0 && std::isfinite(rate) && info.t_end > info.t_start)
    window = "strain " + fmt(info.t_start * rate, 2) + "–" + fmt(info.t_end * rate, 2) + ", ";
  return "Profiles of " + info.source + "\n" + info.flow + ", " + window +
         std::to_string(info.n_frames) + " snapshots; simulation units a = η = ρ = 1";
}

Panel profile_panel(const ProfileResult& r, const std::string& t, const std::string& yl,
                    const Column& c, bool logy = false) {
  Panel p;
  p.title = t;
  p.xlabel = "y / a";
  p.ylabel = yl;
  p.logy = logy;
  p.series.push_back(series("", r.y, c.value, SeriesStyle::measured, 0, c.error));
  return p;
}

// The imposed streaming velocity and its gradient (the paper's Fig. 1b, c): where the
// particles lag it, the suspension creeps instead of following the imposed flow.
void add_imposed_flow(Panel& ux, Panel& gd, const ProfileRunInfo& info, double ly) {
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

Panel normal_stress_panel(const ProfileResult& r) {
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
  return p;
}

Column shear_stress(const ProfileResult& r) {
  Column sxy;
  for (std::size_t b = 0; b < r.y.size(); ++b) {
    sxy.value.push_back(r.sigma[9 * b + 1]);
    sxy.error.push_back(r.sigma_err[9 * b + 1]);
  }
  return sxy;
}

Panel volume_fraction_panel(const ProfileResult& r) {
  Panel p;
  p.title = "volume fraction";
  p.xlabel = "y / a";
  p.ylabel = "φ";
  p.series.push_back(series("by centre", r.y, r.phi.value, SeriesStyle::line, 0));
  p.series.push_back(series("slab overlap", r.y, r.phi_overlap.value, SeriesStyle::line, 1));
  return p;
}

}  // namespace

Figure figure_profiles(const ProfileResult& r, const ProfileRunInfo& info) {
  Figure f;
  f.columns = 3;
  f.panel_width = 3.8;
  f.panel_height = 3.2;
  const double ly = r.geometry.ly;
  f.title = profiles_title(r, info);
  Panel ux = profile_panel(r, "particle velocity", "u_x", r.ux),
        gd = profile_panel(r, "shear rate", "du_x/dy", r.gammadot);
  if (info.flow == "sinusoidal" && info.kappa > 0 && ly > 0 && std::isfinite(ly))
    add_imposed_flow(ux, gd, info, ly);
  f.panels.push_back(ux);
  f.panels.push_back(gd);
  f.panels.push_back(profile_panel(r, "velocity fluctuation", "δu", r.du));
  f.panels.push_back(normal_stress_panel(r));
  f.panels.push_back(profile_panel(r, "shear stress", "σ_{xy}", shear_stress(r)));
  f.panels.push_back(volume_fraction_panel(r));
  f.panels.push_back(profile_panel(r, "viscous number", "J", r.J, true));
  Column mu = r.mu;
  for (double& m : mu.value) m = std::abs(m);
  f.panels.push_back(profile_panel(r, "friction coefficient", "|μ|", mu));
  f.panels.push_back(profile_panel(r, "suspension temperature", "Θ_s", r.theta, true));
  if (ly > 0 && std::isfinite(ly))
    for (auto& p : f.panels) {
      p.xmin = 0;
      p.xmax = ly;
    }
  return f;
}

namespace {

// x of the rheology panels: strain (the imposed shear rate, or the largest one of an
// inhomogeneous flow, times t), or t where the run records neither.
struct StrainAxis {
  double rate = 0;
  bool by_strain = false;
  std::vector<double> of(const std::vector<double>& t) const {
    std::vector<double> x(t);
    if (by_strain)
      for (double& v : x) v *= rate;
    return x;
  }
};

// Steady state: the later MSER-5 start of P and mu (what `profiles` averages over).
double steady_start(const RunReader& run) {
  double t0 = NAN;
  for (const char* n : {"pressure", "mu"}) {
    if (!run.has_observable(n)) continue;
    const Series s = run.observable(n);
    if (s.time.size() < 20) continue;
    const double t = mser_start(s.time, s.value).start_time;
    t0 = std::isfinite(t0) ? std::max(t0, t) : t;
  }
  return t0;
}

// One observable against strain, its steady mean in the title.
Panel observable_panel(const RunReader& run, const StrainAxis& ax, double t0, const char* name,
                       const std::string& title, const std::string& yl, bool absolute) {
  Panel p;
  p.xlabel = ax.by_strain ? "strain" : "t";
  p.ylabel = yl;
  p.logy = false;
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
  p.series.push_back(series("", ax.of(s.time), s.value, SeriesStyle::trace, 0));
  if (std::isfinite(t0)) p.vlines.push_back(ax.by_strain ? t0 * ax.rate : t0);
  return p;
}

// The start-up transient (mu is large while P is still ~0) would squash the steady part: the
// y range fitted to the samples after the first tenth of the run.
void fit_range_after_startup(Panel& p) {
  if (p.series.empty() || p.series[0].y.empty()) return;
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

}  // namespace

Figure figure_rheology(const RunReader& run) {
  Figure f;
  f.columns = 2;
  f.panel_width = 4.2;
  f.panel_height = 3.0;
  const auto& prm = run.parameters();
  std::string src = run.filename();
  if (const auto k = src.find_last_of('/'); k != std::string::npos) src = src.substr(k + 1);
  f.title = "Box averages of " + src + " (" + prm.flow() + "; dashed line: steady state starts)";
  StrainAxis ax;
  ax.rate = prm.number(params::find("shear_rate"));
  if (!(ax.rate > 0)) ax.rate = prm.number(params::find("max_shear_rate"));
  ax.by_strain = ax.rate > 0;
  const double t0 = steady_start(run);
  f.panels.push_back(observable_panel(run, ax, t0, "mu", "friction coefficient", "|μ|", true));
  f.panels.push_back(observable_panel(run, ax, t0, "viscous_number", "viscous number", "J", false));
  f.panels.push_back(observable_panel(run, ax, t0, "pressure", "pressure", "P", false));
  f.panels.push_back(observable_panel(run, ax, t0, "contact_number", "contact number", "Z", false));
  for (auto& p : f.panels) fit_range_after_startup(p);
  return f;
}

}  // namespace densus::analysis
