// Figures from real data: panels whose every value is NaN or unusable on a log axis (a
// quantity undefined in every bin) must still render, with the other panels intact. The
// rheology figure (`plot rheology RUN`) draws a run's time series against strain.
#include <gtest/gtest.h>
#include <unistd.h>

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
  const auto dir = std::filesystem::temp_directory_path() /
                   ("densus_test_legend_" + std::to_string(::getpid()));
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
