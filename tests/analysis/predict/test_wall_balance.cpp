// The momentum balance of a wall-bounded run against its walls (wall_balance.hpp) on a
// manufactured channel profile whose stress is the exact integral of a drag that is constant
// in each bin; the walls' record (wall_record.hpp) in profile files, in seed averages, and the
// flows' U(y).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "output/figures.hpp"
#include "predict/wall_balance.hpp"
#include "profiles/profile_average.hpp"
#include "profiles/profile_io.hpp"

using namespace densus::analysis;

namespace {
const double kLy = 24, kYb = 4.2, kYt = 19.8, kUmax = 0.02, kLd = 1.5;
const std::size_t kBins = 24;

// Channel between walls, bins of width 1: phi 0.5 in the gap (0 in the wall layers), the
// particles slipping behind U by 0.1 U, so the drag per volume is constant in each bin and
// its integral from y = 0 to a bin centre is exact by the midpoint rule; sigma_xy is the
// balance's tau_bottom - G there. The walls took tau_bottom, tau_top = D - tau_bottom and the
// drag D, each with error 1e-3.
ProfileResult channel(double tau_bottom) {
  ProfileResult r;
  r.geometry = {10, kLy, 10, kBins};
  r.drag_length = kLd;
  Column* cols[] = {&r.n,       &r.phi, &r.phi_overlap, &r.ux, &r.gammadot, &r.du,
                    &r.P_local, &r.P,   &r.mu,          &r.J,  &r.theta};
  for (auto* c : cols) c->value.assign(kBins, 0.0), c->error.assign(kBins, 1e-4);
  r.sigma.assign(9 * kBins, 0.0);
  r.sigma_err.assign(9 * kBins, 1e-4);
  r.walls.on = true;
  r.walls.flow = "channel";
  r.walls.y_bottom = kYb;
  r.walls.y_top = kYt;
  r.walls.u_max = kUmax;
  r.walls.n_samples = 100;
  double G = 0;
  for (std::size_t k = 0; k < kBins; ++k) {
    const double y = static_cast<double>(k) + 0.5, s = (y - kYb) / (kYt - kYb);
    r.y.push_back(y);
    const bool gap = s > 0 && s < 1;
    r.wall_region.push_back(!gap ? 2 : (y - 0.5 < kYb + 2.8 || y + 0.5 > kYt - 2.8) ? 1 : 0);
    const double U = gap ? 4 * kUmax * s * (1 - s) : 0.0;
    r.phi.value[k] = gap ? 0.5 : 0.0;
    r.ux.value[k] = gap ? 0.9 * U : std::nan("");               // empty bins have no velocity
    const double f = 9 * r.phi.value[k] * 0.1 * U / (2 * kLd);  // eta = a = 1
    r.sigma[9 * k + 1] = tau_bottom - (G + f / 2);
    r.sigma[9 * k + 4] = -0.03;  // sigma_yy, uniform
    G += f;
  }
  r.walls.bottom.value = {tau_bottom, -0.03, 0};
  r.walls.top.value = {G - tau_bottom, 0.03, 0};
  r.walls.drag.value = {G, 0, 0};
  for (auto* m : {&r.walls.bottom, &r.walls.top, &r.walls.drag}) m->error = {1e-3, 1e-3, 1e-3};
  return r;
}

std::string temp(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("densus_wallbal_" + name)).string();
}

void expect_refused(const ProfileResult& r, const std::string& what, double max_z = 3) {
  try {
    check_wall_balance(r, "p.h5", max_z);
    ADD_FAILURE() << "accepted: " << what;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(WallBalance, ManufacturedChannelClosesExactly) {
  const auto r = channel(0.02);
  const auto b = check_wall_balance(r, "p.h5");
  const double D = r.walls.drag.value[0];
  EXPECT_GT(D, 0.01);
  EXPECT_NEAR(b.drag_profile.value, D, 1e-14);
  EXPECT_NEAR(b.tau_bottom_profile.value, 0.02, 1e-14);
  EXPECT_NEAR(b.tau_top_profile.value, D - 0.02, 1e-14);
  EXPECT_NEAR(b.z_bottom, 0, 1e-9);
  EXPECT_NEAR(b.z_top, 0, 1e-9);
  EXPECT_NEAR(b.z_steady, 0, 1e-9);
  EXPECT_NEAR(b.sigma_yy_profile.value, -0.03, 1e-15);
  EXPECT_NEAR(b.z_normal_bottom, 0, 1e-9);
  EXPECT_NEAR(b.z_normal_top, 0, 1e-9);
  EXPECT_TRUE(b.closes);
  // interior bins: wholly more than 2.8 inside the planes, centres 7.5 ... 16.5
  EXPECT_EQ(b.n_interior, 10u);
  for (std::size_t k = 0; k < kBins; ++k) EXPECT_NEAR(b.sigma_xy[k], b.walls_line[k], 1e-14);
  // the drag of a bin with no particle is zero, not NaN
  EXPECT_EQ(b.drag.front(), 0.0);
  EXPECT_TRUE(std::isfinite(b.G.back()));
  EXPECT_NE(wall_balance_line(b).find("closes against the walls"), std::string::npos);
  EXPECT_NE(wall_balance_text(b).find("shear stress on the top wall"), std::string::npos);
  // the figure: sigma_xy with the walls' line and their stresses at the planes, and f
  const auto fig = figure_wall_balance(b);
  ASSERT_EQ(fig.panels.size(), 2u);
  EXPECT_EQ(fig.panels[0].vlines, (std::vector<double>{kYb, kYt}));
  const auto& walls = fig.panels[0].series.back();
  EXPECT_EQ(walls.x, (std::vector<double>{kYb, kYt}));
  EXPECT_DOUBLE_EQ(walls.y[1], -r.walls.top.value[0]);
  EXPECT_NE(fig.title.find("closes"), std::string::npos);
}

TEST(WallBalance, FailsWithoutTheDragOrWithOtherWallStresses) {
  // the drag left out of the profile (particles at U): the interior stress no longer meets
  // the walls
  auto r = channel(0.02);
  for (std::size_t k = 0; k < kBins; ++k)
    if (std::isfinite(r.ux.value[k])) r.ux.value[k] = r.ux.value[k] / 0.9;
  auto b = check_wall_balance(r, "p.h5");
  EXPECT_FALSE(b.closes);
  EXPECT_GT(std::abs(b.z_drag), 3);
  // the bottom wall's stress off by 5 errors: that wall and the top (D - tau_bottom) fail
  r = channel(0.02);
  r.walls.bottom.value[0] += 5e-3;
  b = check_wall_balance(r, "p.h5");
  EXPECT_FALSE(b.closes);
  EXPECT_LT(b.z_bottom, -3);
  EXPECT_NEAR(b.z_drag, 0, 1e-9);
  EXPECT_NE(wall_balance_line(b).find("does NOT close"), std::string::npos);
  // ... and a wider tolerance lets it pass
  EXPECT_TRUE(check_wall_balance(r, "p.h5", 6).closes);
}

TEST(WallBalance, BadInputIsRefused) {
  auto r = channel(0.02);
  expect_refused(r, "--max-z = 0 is out of range", 0);
  r.walls.n_samples = 0;
  expect_refused(r, "records no wall stresses");
  r = channel(0.02);
  r.drag_length = std::nan("");
  expect_refused(r, "no /@drag_length");
  r = channel(0.02);
  r.wall_region.assign(kBins, 1);
  expect_refused(r, "0 bins in the gap's interior");
  r = channel(0.02);
  r.walls.on = false;
  expect_refused(r, "not a profile of a wall-bounded run");
}

TEST(WallRecord, FlowsAcrossTheGap) {
  WallRecord w;
  w.y_bottom = 2;
  w.y_top = 12;
  w.flow = "couette";
  w.v_bottom = -0.1;
  w.v_top = 0.1;
  EXPECT_DOUBLE_EQ(wall_flow_ux(w, 7), 0.0);
  EXPECT_DOUBLE_EQ(wall_flow_ux(w, 0), -0.1);  // the nearer wall's velocity outside
  EXPECT_DOUBLE_EQ(wall_flow_ux(w, 14), 0.1);
  w.flow = "channel";
  w.u_max = 0.3;
  EXPECT_DOUBLE_EQ(wall_flow_ux(w, 7), 0.3);
  EXPECT_DOUBLE_EQ(wall_flow_ux(w, 4.5), 4 * 0.3 * 0.25 * 0.75);
  EXPECT_DOUBLE_EQ(wall_flow_ux(w, 1), 0.0);
  // a natural cubic spline through samples of a straight line is that line
  w.flow = "tabulated";
  w.flow_samples = {-0.1, -0.05, 0.0, 0.05, 0.1};
  for (double y : {2.0, 3.3, 7.0, 11.9, 12.0})
    EXPECT_NEAR(wall_flow_ux(w, y), -0.1 + 0.02 * (y - 2), 1e-15);
  EXPECT_NEAR(wall_flow_ux(w, 20), 0.1, 1e-15);
  w.flow_samples = {0, 1};
  EXPECT_THROW(wall_flow_ux(w, 5), InputError);
}

TEST(WallRecord, ProfileFilesAndSeedAveragesKeepTheWalls) {
  auto r = channel(0.02);
  r.n_frames = 10;
  ProfileRunInfo info;
  info.source = "run.h5";
  info.flow = "channel";
  info.n_frames = 10;
  write_profiles_h5(temp("a.h5"), r, info);
  ProfileInput a;
  read_profiles_h5(temp("a.h5"), a.result, a.info);
  EXPECT_EQ(a.result.wall_region, r.wall_region);
  ASSERT_TRUE(a.result.walls.on);
  EXPECT_EQ(a.result.walls.flow, "channel");
  EXPECT_DOUBLE_EQ(a.result.walls.u_max, kUmax);
  EXPECT_EQ(a.result.walls.top.value, r.walls.top.value);
  EXPECT_EQ(a.result.walls.drag.error, r.walls.drag.error);
  EXPECT_EQ(a.result.walls.n_samples, 100u);
  // an average of two runs: the walls' stresses averaged (here equal), the samples pooled
  ProfileInput b = a;
  b.result.walls.bottom.value[0] = 0.03;
  ProfileRunInfo out;
  const auto avg = average_profiles({a, b}, out);
  ASSERT_TRUE(avg.walls.on);
  EXPECT_EQ(avg.wall_region, r.wall_region);
  EXPECT_EQ(avg.walls.n_samples, 200u);
  EXPECT_NEAR(avg.walls.bottom.value[0], 0.025, 1e-15);
  EXPECT_NEAR(avg.walls.bottom.error[0], 0.005, 1e-12);  // the spread of the two
  EXPECT_DOUBLE_EQ(avg.walls.top.value[0], r.walls.top.value[0]);
  // runs of other walls are not one state point
  b.result.walls.y_top = 19;
  try {
    average_profiles({a, b}, out);
    ADD_FAILURE() << "averaged runs of different walls";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("their walls differ (y_top 19 against 19.8)"),
              std::string::npos)
        << e.what();
  }
  b = a;
  b.result.walls = WallRecord{};
  EXPECT_THROW(average_profiles({a, b}, out), InputError);
}
