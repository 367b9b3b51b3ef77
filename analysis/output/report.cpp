#include "output/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "output/collapse_results.hpp"
#include "output/figures.hpp"
#include "output/fit_results.hpp"
#include "output/prediction_results.hpp"
#include "profiles/profile_io.hpp"

namespace densus::analysis {

namespace {
std::string num(double v, double e = NAN) {
  char b[64];
  if (std::isfinite(e) && e > 0) {
    // value with as many digits as its error warrants (2 significant digits of the error)
    const int d = std::max(0, 1 - static_cast<int>(std::floor(std::log10(e))));
    std::snprintf(b, sizeof b, "%.*f ± %.*f", d, v, d, e);
  } else {
    std::snprintf(b, sizeof b, "%.4g", v);
  }
  return b;
}

void law_table(std::ostringstream& s, const std::vector<LawFit>& laws) {
  s << "| law | parameters | χ²/dof | points |\n|---|---|---|---|\n";
  for (const auto& l : laws) {
    s << "| `" << l.name << "`: " << l.formula << " | ";
    for (std::size_t k = 0; k < l.value.size(); ++k)
      s << (k ? "; " : "") << (k < l.names.size() ? l.names[k] : "?") << " = "
        << num(l.value[k], l.error[k]);
    for (std::size_t k = 0; k < l.fixed.size() && k < l.fixed_names.size(); ++k)
      s << "; " << l.fixed_names[k] << " = " << num(l.fixed[k]) << " (fixed)";
    s << " | " << num(l.chi2_red) << " | " << l.n_points << " |\n";
  }
}

std::string figure(const Figure& f, const std::string& dir, const std::string& name) {
  render(f, (std::filesystem::path(dir) / name).string());
  return "![" + name + "](" + name + ".png)  \n*[SVG](" + name + ".svg), data `" + name +
         ".dat`, script `" + name + ".gp`*\n\n";
}
// Section 1: the first three profile files, each drawn if inhomogeneous.
void profiles_section(std::ostringstream& s, const ReportInputs& in, const std::string& dir) {
  int k = 0;
  for (const auto& pf : in.profiles) {
    if (k >= 3) break;
    ProfileResult r;
    ProfileRunInfo info;
    read_profiles_h5(pf, r, info);
    if (k == 0) s << "## 1. Profiles\n\n";
    s << "**" << pf << "** (" << info.flow << ", " << info.n_frames
      << " snapshots from t = " << num(info.t_start) << ", steady state by " << info.t_start_method
      << "): box phi = " << num(r.box.phi) << ", P = " << num(r.box.P, r.box.P_err)
      << ", mu = " << num(r.box.mu, r.box.mu_err);
    if (std::isfinite(r.box.J)) s << ", J = " << num(r.box.J, r.box.J_err);
    s << ", Theta_s = " << num(r.box.theta, r.box.theta_err) << ".\n\n";
    if (!info.homogeneous)
      s << figure(figure_profiles(r, info), dir, "profiles_" + std::to_string(k + 1));
    ++k;
  }
}

// Section 2: the homogeneous laws, drawn with the collapse's inhomogeneous points where given.
void laws_section(std::ostringstream& s, const ReportInputs& in, const std::string& dir) {
  s << "## 2. Homogeneous constitutive laws\n\n";
  auto pts = read_points_h5(in.fit);
  const auto laws = read_laws_h5(in.fit);
  s << "Fitted to " << pts.size() << " homogeneous state points by Levenberg–Marquardt (GSL), "
    << "errors from the covariance matrix.\n\n";
  law_table(s, laws);
  s << "\n";
  if (!in.collapse.empty())
    for (const auto& p : read_points_h5(in.collapse))
      if (!p.homogeneous) pts.push_back(p);
  s << figure(figure_laws(pts, laws), dir, "laws");
}

// Section 3: the master curves with the paper's and the optimised weights.
void collapse_section(std::ostringstream& s, const ReportInputs& in, const std::string& dir) {
  const auto c = read_collapse_h5(in.collapse);
  s << "## 3. Scaling relations (" << c.system << ")\n\n";
  s << c.points.size() << " state points; phi_J^H = " << num(c.phi_JH)
    << " splits F1a. Master curves with the paper's weights:\n\n";
  law_table(s, c.laws_paper);
  s << "\n" << figure(figure_collapse(c, false), dir, "collapse_paper");
  s << "### Optimised weights\n\nHoudayer–Hartmann quality S (≈1 for a collapse within errors); "
       "uncertainty from the S_min + 1 interval and a bootstrap over runs.\n\n"
       "| relation | weight | optimum | S+1 interval | bootstrap sd | S_min | paper value | "
       "S(paper) | S(paper)/S_min |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& o : c.optima)
    s << "| " << o.relation << " | " << o.weight_name << " | " << num(o.optimum) << " | ["
      << num(o.lo_S1) << ", " << num(o.hi_S1) << "] | " << num(o.bootstrap_sd) << " | "
      << num(o.S_min) << " | " << num(o.paper_value) << " | " << num(o.S_paper) << " | "
      << num(o.S_paper / o.S_min) << " |\n";
  s << "\n" << figure(figure_quality(c), dir, "collapse_quality");
  s << figure(figure_collapse(c, true), dir, "collapse_optimum");
}

// The wall-bounded predictions: their errors without the near-wall bins beside those over
// all bins, and the predicted wall stresses.
void walls_table(std::ostringstream& s, const std::vector<PredictionOutput>& ps) {
  if (std::none_of(ps.begin(), ps.end(), [](const auto& p) { return p.walls.on; })) return;
  s << "Wall-bounded runs: the same errors over all bins and without the bins within the "
       "near-wall width of a wall plane (all / away from the walls), and the predicted shear "
       "stresses on the walls (the run's measured ones in brackets).\n\n"
       "| run | flow | near-wall width | bins away | phi (abs.) | J | mu | Theta_s | "
       "tau bottom | tau top |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : ps) {
    if (!p.walls.on) continue;
    const auto& w = p.walls;
    auto tau = [](double pred, double meas) {
      return num(pred) + (std::isfinite(meas) ? " (" + num(meas) + ")" : std::string());
    };
    auto pair = [&](double all, double core) {
      return p.has_measured ? num(all) + " / " + num(core) : std::string();
    };
    s << "| " << (p.has_measured ? p.measured_source : std::string("(none)")) << " | " << p.flow
      << " | " << num(w.near_wall_width) << " | " << w.n_core << " of " << p.result.y.size()
      << " | " << pair(p.rms_abs_phi, w.rms_abs_phi) << " | " << pair(p.rms_J, w.rms_J) << " | "
      << pair(p.rms_mu, w.rms_mu) << " | " << pair(p.rms_theta, w.rms_theta) << " | "
      << tau(p.result.wall_stress_bottom, w.measured_tau_bottom) << " | "
      << tau(p.result.wall_stress_top, w.measured_tau_top) << " |\n";
  }
  s << "\n";
}

// Section 4: the predictions' errors in one table, then each one's text and figure.
void predictions_section(std::ostringstream& s, const ReportInputs& in, const std::string& dir) {
  s << "## 4. Predictions from the imposed flow\n\n"
       "Errors over the bins: phi as the RMS of phi_pred - phi_meas (absolute), J, mu (as |mu|) "
       "and Theta_s as the RMS relative error sqrt(mean(((pred - meas)/meas)^2)).\n\n"
       "| run | flow | phi_bar | P predicted | P measured | max residual | phi (abs.) | J | mu | "
       "Theta_s |\n|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<PredictionOutput> ps;
  for (const auto& f : in.predictions) ps.push_back(read_prediction_h5(f));
  for (const auto& p : ps) {
    s << "| " << (p.has_measured ? p.measured_source : std::string("(none)")) << " | " << p.flow
      << " | " << num(p.phi_bar) << " | " << num(p.result.P) << " | "
      << (p.has_measured ? num(p.measured_P) : "") << " | " << num(p.result.residual) << " | ";
    if (p.has_measured)
      s << num(p.rms_abs_phi) << " | " << num(p.rms_J) << " | " << num(p.rms_mu) << " | "
        << num(p.rms_theta) << " |\n";
    else
      s << " | | | |\n";
  }
  s << "\n";
  walls_table(s, ps);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    s << "```\n" << prediction_text(ps[i]) << "```\n\n";
    s << figure(figure_prediction(ps[i]), dir,
                ps.size() == 1 ? "prediction" : "prediction_" + std::to_string(i + 1));
  }
}
}  // namespace

std::string write_report(const ReportInputs& in) {
  if (in.fit.empty() && in.collapse.empty() && in.predictions.empty() && in.profiles.empty())
    throw InputError("report: give at least one of --fit, --collapse, --prediction, --profiles");
  std::filesystem::create_directories(in.output_dir);
  const std::string dir = in.output_dir;
  std::ostringstream s;
  s << "# " << in.title << "\n\n";
  s << "Generated by `densus-analyze report`; definitions and methods in docs/ANALYSIS.md "
       "(SPEC §6–8). Homogeneous data are black filled circles (drawn on top), inhomogeneous runs "
       "coloured open symbols keyed by their phi_bar, fits black lines over the range of the "
       "data they were fitted to, predictions green lines; error bars are one standard error "
       "(block averages, propagated as independent into the scaled quantities).\n\n";

  profiles_section(s, in, dir);
  if (!in.fit.empty()) laws_section(s, in, dir);
  if (!in.collapse.empty()) collapse_section(s, in, dir);
  if (!in.predictions.empty()) predictions_section(s, in, dir);
  const std::string path = (std::filesystem::path(dir) / "report.md").string();
  write_text(path, s.str());
  return path;
}

}  // namespace densus::analysis
