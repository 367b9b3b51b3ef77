// The homogeneous laws with their fits (the paper's Figs. 3 and 5).
#include "output/figure_parts.hpp"
#include "output/figures.hpp"

namespace densus::analysis {

using namespace figure_parts;

namespace {

// The fitted law `name` on the grid xs, titled with its formula (empty when not fitted).
PlotSeries law_curve(const std::vector<LawFit>& fits, const std::string& name,
                     const std::vector<double>& xs) {
  const LawFit* l = find_law(fits, name);
  PlotSeries s = series("", {}, {}, SeriesStyle::fit);
  if (!l) return s;
  s.title = "fit: " + l->formula;
  for (double x : xs) {
    s.x.push_back(x);
    s.y.push_back(eval_law(*l, x));
  }
  return s;
}

}  // namespace

Figure figure_laws(const std::vector<Point>& pts, const std::vector<LawFit>& fits) {
  Figure f;
  f.columns = 2;
  f.panel_height = 4.2;  // room for the legend of every run below the panel
  f.title = "Homogeneous laws (lines: fits to the homogeneous points; bars: 1 s.e.)";
  std::vector<Point> hom;
  for (const auto& p : pts)
    if (p.homogeneous) hom.push_back(p);
  const auto& base = hom.size() >= 2 ? hom : pts;  // curves span the fitted (homogeneous) data
  const auto [jlo, jhi] = positive_range(base, [](const Point& p) { return p.J; });
  const auto [tlo, thi] = positive_range(base, [](const Point& p) { return p.theta; });
  const auto Jg = logspace(jlo / 1.5, jhi * 1.5, 200), Tg = logspace(tlo / 1.5, thi * 1.5, 200);
  using V3 = std::array<double, 3>;
  Panel a{"(a) μ(J)", "J", "μ", true, false, {}, {}};
  add_points(a, pts, [](const Point& p) { return V3{p.J, p.mu, p.mu_err}; });
  a.series.push_back(law_curve(fits, "mu_J", Jg));
  Panel b{"(b) φ(J)", "J", "φ", true, false, {}, {}};
  add_points(b, pts, [](const Point& p) { return V3{p.J, p.phi, p.phi_err}; });
  b.series.push_back(law_curve(fits, "phi_J", Jg));
  Panel c{"(c) Θ_s(J)", "J", "Θ_s", true, true, {}, {}};
  add_points(c, pts, [](const Point& p) { return V3{p.J, p.theta, p.theta_err}; });
  c.series.push_back(law_curve(fits, "theta_J", Jg));
  Panel d{"(d) φ(Θ_s)", "Θ_s", "φ", true, false, {}, {}};
  add_points(d, pts, [](const Point& p) { return V3{p.theta, p.phi, p.phi_err}; });
  d.series.push_back(law_curve(fits, "phi_Theta", Tg));
  f.panels = {a, b, c, d};
  for (auto& p : f.panels) fit_yrange(p);
  return f;
}

}  // namespace densus::analysis
