// The predicted profiles against the measured ones, with their bands (the paper's Fig. 7).
#include <cmath>

#include "output/figure_parts.hpp"
#include "output/figures.hpp"

namespace densus::analysis {

using namespace figure_parts;

namespace {
// A wall-bounded prediction: the velocity panel, and in every panel the wall planes and the
// edges of the near-wall layers (dashed guides), the errors without those layers ("away") in
// the titles after those over all bins.
void add_walls(Figure& f, const PredictionOutput& pr, bool bands) {
  const auto& w = pr.walls;
  const auto& r = pr.result;
  Panel u;
  u.title = "(e) u_x";
  if (pr.has_measured) u.title += " (RMS error " + fmt(w.rms_abs_u_all, 2) + ")";
  u.xlabel = "y / a";
  u.ylabel = "u_x";
  if (pr.has_measured)
    u.series.push_back(series("simulation", pr.m_y, w.m_u, SeriesStyle::measured, 0, w.m_u_err));
  u.series.push_back(series("prediction", r.y, r.u, SeriesStyle::prediction));
  u.series.push_back(series("U (imposed)", r.y, r.U, SeriesStyle::line, 1));
  if (bands && pr.bands.u_lo.size() == r.y.size()) {
    u.series.push_back(series("68 % band", r.y, pr.bands.u_lo, SeriesStyle::band));
    u.series.push_back(series("", r.y, pr.bands.u_hi, SeriesStyle::band));
  }
  f.panels.push_back(u);
  // guides: the wall planes and the inner edges of the near-wall layers (errors "away" from
  // the walls leave those layers out)
  const double away[4] = {w.y_bottom, w.y_bottom + w.near_wall_width, w.y_top - w.near_wall_width,
                          w.y_top};
  for (auto& p : f.panels) p.vlines.assign(away, away + 4);
  if (!pr.has_measured) return;
  const std::string core[4] = {fmt(w.rms_abs_phi, 3), fmt(w.rms_J, 2), fmt(w.rms_mu, 2),
                               fmt(w.rms_theta, 2)};
  for (int k = 0; k < 4; ++k) f.panels[static_cast<std::size_t>(k)].title += "; away " + core[k];
  f.panels.back().title += "; away " + fmt(w.rms_abs_u, 2);
}
}  // namespace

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
  if (pr.walls.on) add_walls(f, pr, bands);
  return f;
}

}  // namespace densus::analysis
