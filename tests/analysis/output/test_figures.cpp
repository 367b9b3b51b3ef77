// Figures from real data: panels whose every value is NaN or unusable on a log axis (a
// quantity undefined in every bin) must still render, with the other panels intact. The
// rheology figure (`plot rheology RUN`) draws a run's time series against strain.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "output/figures.hpp"
#include "output/plot_gnuplot.hpp"
#include "profiles/run_reader.hpp"
#include "synthetic_run.hpp"

using namespace densus::analysis;

TEST(Figures, EmptyPanelsRender) {
  // per process: other checkouts run this test at the same time
  const auto dir = std::filesystem::temp_directory_path() /
                   ("densus_test_figures_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Figure f;
  Panel ok, nan_only, log_nonpositive;
  PlotSeries s;
  s.x = {1, 2, 3};
  s.y = {1, 4, 9};
  ok.series.push_back(s);
  s.y = {NAN, NAN, NAN};
  nan_only.series.push_back(s);
  s.y = {0, -1, 0};
  log_nonpositive.logy = true;
  log_nonpositive.series.push_back(s);
  f.panels = {ok, nan_only, log_nonpositive};
  const auto files = render(f, (dir / "fig").string());
  ASSERT_EQ(files.size(), 2u);
  for (const auto& p : files) EXPECT_GT(std::filesystem::file_size(p), 1000u) << p;
  std::ifstream gp(dir / "fig.gp");
  std::stringstream text;
  text << gp.rdbuf();
  // one data block (the usable panel), two placeholders
  std::size_t n = 0;
  for (auto k = text.str().find("'no data'"); k != std::string::npos;
       k = text.str().find("'no data'", k + 1))
    ++n;
  EXPECT_EQ(n, 2u);
  std::filesystem::remove_all(dir);
}

TEST(Figures, RheologyAgainstStrain) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("densus_test_rheology_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string fn = (dir / "shear.h5").string();
  {
    densus::testing::SyntheticRun run;
    run.flow = "simple_shear";
    run.shear_rate = 0.01;
    run.radius = {0.5, 0.5, 0.5, 0.5};
    densus::testing::SyntheticWriter w(fn, run);  // observables: pressure and mu only
    for (int k = 0; k < 60; ++k) {
      densus::testing::SyntheticFrame f;
      f.time = 10.0 * k;
      const double p = k < 10 ? 0.1 * k : 1.0 + 0.01 * (k % 3);  // start-up, then steady
      for (int i = 0; i < 4; ++i) {
        f.position.insert(f.position.end(), {1.0, 2.0 * i + 1, 1.0});
        f.velocity.insert(f.velocity.end(), {0.01 * (2.0 * i + 1), 0, 0});
        f.stress.insert(f.stress.end(), {-p, 0.4 * p, 0, 0.4 * p, -p, 0, 0, 0, -p});
      }
      w.append_frame(f);
    }
  }
  const RunReader reader(fn);
  const Figure fig = figure_rheology(reader);
  ASSERT_EQ(fig.panels.size(), 4u);  // mu, J, P, Z
  const Panel& mu = fig.panels[0];
  ASSERT_EQ(mu.series.size(), 1u);
  ASSERT_EQ(mu.series[0].x.size(), 60u);
  EXPECT_EQ(mu.xlabel, "strain");
  EXPECT_NEAR(mu.series[0].x.back(), 0.01 * 590.0, 1e-12);  // strain = shear rate x time
  EXPECT_NEAR(mu.series[0].y.back(), 0.4, 1e-9);            // |mu| = sigma_xy / P
  EXPECT_NE(mu.title.find("steady mean 0.4"), std::string::npos) << mu.title;
  ASSERT_EQ(mu.vlines.size(), 1u);  // start of the steady state, after the start-up
  EXPECT_GT(mu.vlines[0], 0.0);
  EXPECT_LT(mu.vlines[0], 0.01 * 590.0 / 2);
  // series the file lacks: a titled placeholder panel, not an error
  EXPECT_NE(fig.panels[1].title.find("not in the run file"), std::string::npos);
  EXPECT_NE(fig.panels[3].title.find("not in the run file"), std::string::npos);
  const auto files = render(fig, (dir / "rheology").string());
  ASSERT_EQ(files.size(), 2u);
  for (const auto& p : files) EXPECT_GT(std::filesystem::file_size(p), 1000u) << p;
  std::filesystem::remove_all(dir);
}

TEST(Figures, LegendsBelowGetTheirOwnMargin) {
  // gnuplot 5.4's own margin for `set key below` lets the legend cover the x label: render
  // reserves one, the same for every panel of the row with a legend, none for other rows.
  const auto dir =
      std::filesystem::temp_directory_path() / ("densus_test_legend_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  Figure f;
  f.columns = 2;
  PlotSeries s;
  s.x = {1, 2, 3};
  s.y = {1, 4, 9};
  Panel plain, legend;
  plain.series.push_back(s);
  for (const char* t : {"first", "second", "third"}) {
    s.title = t;
    legend.series.push_back(s);
  }
  f.panels = {plain, legend, plain, plain};  // row 1: a legend (3 entries); row 2: none
  render(f, (dir / "fig").string());
  std::ifstream gp(dir / "fig.gp");
  std::stringstream text;
  text << gp.rdbuf();
  const std::string g = text.str();
  std::vector<std::size_t> starts;
  for (auto k = g.find("reset\n"); k != std::string::npos; k = g.find("reset\n", k + 1))
    starts.push_back(k);
  ASSERT_EQ(starts.size(), 4u);
  starts.push_back(g.size());
  for (std::size_t i = 0; i < 4; ++i) {
    const std::string panel = g.substr(starts[i], starts[i + 1] - starts[i]);
    EXPECT_EQ(panel.find("set bmargin") != std::string::npos, i < 2) << i << "\n" << panel;
  }
  std::filesystem::remove_all(dir);
}

// The report's figures as a reader sees them: runs keyed by phi_bar, homogeneous points drawn on
// top, error bars, fits only over their data, the weights and errors the tables give.
namespace {
Point point(double phi, double J, bool hom, int set) {
  Point p;
  p.phi = phi;
  p.J = J;
  p.mu = 0.3 + J;
  p.theta = 0.5 * J;
  p.phi_err = 0.002;
  p.J_err = 0.1 * J;
  p.mu_err = 0.01;
  p.theta_err = 0.05 * J;
  p.homogeneous = hom;
  p.set = set;
  return p;
}

CollapseOutput rods_collapse() {
  CollapseOutput c;
  c.system = "rods";
  c.phi_JH = 0.62;
  for (int k = 0; k < 5; ++k) c.points.push_back(point(0.50 + 0.02 * k, 0.1 / (k + 1), true, 0));
  // two seeds of phi_bar 0.55 (bins 0.53..0.57) and one run of phi_bar 0.58 (0.56..0.60)
  for (int set = 1; set <= 3; ++set)
    for (int b = 0; b < 5; ++b) {
      const double centre = set == 3 ? 0.58 : 0.55;
      c.points.push_back(point(centre - 0.02 + 0.01 * b, 0.05 / (b + 1), false, set));
    }
  LawFit f1b;
  f1b.name = "F1b";
  f1b.names = {"ln_A0", "ln_A1", "phi_J^IH"};
  f1b.value = {0.7, 4.0, 0.70};  // jamming point well beyond the densest point (0.60)
  f1b.error = {0.04, 0.1, 0.005};
  f1b.fixed_names = {"e", "s"};
  f1b.fixed = {2, 1};
  c.laws_paper = {f1b};
  return c;
}

const PlotSeries* titled(const Panel& p, const std::string& t) {
  for (const auto& s : p.series)
    if (s.title.find(t) != std::string::npos) return &s;
  return nullptr;
}
}  // namespace

TEST(ReportFigures, CollapseKeysRunsByPhiBarWithErrorBars) {
  const Figure f = figure_collapse(rods_collapse(), false);
  ASSERT_EQ(f.panels.size(), 3u);
  EXPECT_EQ(f.columns, 2);  // not a strip of three
  const Panel& b = f.panels[0];
  // s = 1: no "^{1}" on the label
  EXPECT_EQ(b.ylabel, "J/Θ_s");
  EXPECT_EQ(b.title.find("^{1}"), std::string::npos) << b.title;
  // the two seeds of one phi_bar share one series, keyed by it
  ASSERT_NE(titled(b, "IH φ̄ 0.550"), nullptr);
  ASSERT_NE(titled(b, "IH φ̄ 0.580"), nullptr);
  EXPECT_EQ(titled(b, "IH φ̄ 0.550")->x.size(), 10u);
  EXPECT_EQ(titled(b, "one colour per run"), nullptr);
  // the homogeneous points come after the coloured ones (drawn on top)
  std::size_t ih_last = 0, hom = 0;
  for (std::size_t i = 0; i < b.series.size(); ++i) {
    if (b.series[i].style == SeriesStyle::inhomogeneous) ih_last = i;
    if (b.series[i].style == SeriesStyle::homogeneous) hom = i;
  }
  EXPECT_GT(hom, ih_last);
  // error bars: J/Theta_s has relative error sqrt(0.1^2 + 0.1^2)
  const PlotSeries& h = b.series[hom];
  ASSERT_EQ(h.yerr.size(), h.y.size());
  EXPECT_NEAR(h.yerr[0] / h.y[0], std::sqrt(0.02), 1e-9);
  // the fit stays on its data (phi <= 0.60), short of its jamming point at 0.70
  const PlotSeries* fit = titled(b, "F1b");
  ASSERT_NE(fit, nullptr);
  ASSERT_FALSE(fit->x.empty());
  EXPECT_LE(fit->x.back(), 0.60 + 1e-12);
  EXPECT_GE(fit->x.front(), 0.50 - 1e-12);
  // phi ticks every 0.02 over the rounded data range: labels that do not overlap
  EXPECT_DOUBLE_EQ(b.xtics, 0.02);
}

TEST(ReportFigures, QualityTitleGivesTheConstrainedWeight) {
  CollapseOutput c;
  c.system = "spheres";
  OptimumResult o;
  o.relation = "F3";
  o.weight_name = "r";
  o.optimum = 0.287;
  o.paper_value = 1.1;
  o.S_min = 2;
  o.S_paper = 5;
  o.scan_w = {0, 0.5, 1};
  o.scan_S = {3, 2, 5};
  c.optima = {o};
  c.closure_constraint.moved = true;
  c.closure_constraint.constrained.r = 0.351;
  c.closure_constraint.S_F3 = 2.1;
  const Figure f = figure_quality(c);
  ASSERT_EQ(f.panels.size(), 1u);
  EXPECT_NE(f.panels[0].title.find("r = 0.351 (constrained; free 0.287)"), std::string::npos)
      << f.panels[0].title;
  EXPECT_NE(titled(f.panels[0], "constrained (used)"), nullptr);
}

TEST(ReportFigures, PredictionGivesAbsolutePhiErrorAndPressure) {
  PredictionOutput p;
  p.flow = "sinusoidal";
  p.phi_bar = 0.595;
  p.has_measured = true;
  p.rms_abs_phi = 0.0103;
  p.rms_phi = 0.0169;
  p.rms_J = 0.96;
  p.result.P = 0.375;
  p.measured_P = 0.469;
  const Figure f = figure_prediction(p);
  EXPECT_NE(f.panels[0].title.find("RMS error 0.0103"), std::string::npos) << f.panels[0].title;
  EXPECT_EQ(f.panels[0].title.find("0.017"), std::string::npos) << f.panels[0].title;
  EXPECT_NE(f.panels[1].title.find("RMS rel. error 0.96"), std::string::npos);
  EXPECT_NE(f.title.find("P = 0.375"), std::string::npos) << f.title;
  EXPECT_NE(f.title.find("measured 0.469 (error -20 %)"), std::string::npos) << f.title;
}

TEST(ReportFigures, ProfilesShowTheImposedFlow) {
  ProfileResult r;
  r.geometry.ly = 40;
  for (int b = 0; b < 4; ++b) r.y.push_back(5.0 + 10 * b);
  r.sigma.assign(36, 0.0);
  r.sigma_err.assign(36, 0.0);
  ProfileRunInfo info;
  info.flow = "sinusoidal";
  info.kappa = 0.06;
  const Figure f = figure_profiles(r, info);
  const PlotSeries* u = titled(f.panels[0], "imposed U");
  const PlotSeries* g = titled(f.panels[1], "imposed γ̇");
  ASSERT_NE(u, nullptr);
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(*std::max_element(u->y.begin(), u->y.end()), 0.06, 1e-4);
  EXPECT_NEAR(g->y.front(), 0.06 * 2 * M_PI / 40, 1e-12);  // dU/dy at y = 0
  // a homogeneous run has no imposed profile to draw
  info.flow = "simple_shear";
  EXPECT_EQ(titled(figure_profiles(r, info).panels[0], "imposed"), nullptr);
}
