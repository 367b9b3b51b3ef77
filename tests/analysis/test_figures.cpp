// Figures from real data: panels whose every value is NaN or unusable on a log axis (a
// quantity undefined in every bin) must still render, with the other panels intact.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "plot_gnuplot.hpp"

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
