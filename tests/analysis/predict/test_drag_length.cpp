// The momentum balance's l_d from the particles (drag_length.hpp), carried from profile files
// into the collapse result, and the measured-balance check (momentum_balance.hpp) on a
// manufactured bidisperse balance.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "core/error.hpp"
#include "laws/points.hpp"
#include "output/collapse_results.hpp"
#include "predict/momentum_balance.hpp"
#include "profiles/drag_length.hpp"
#include "profiles/profile_io.hpp"

using namespace densus::analysis;

namespace {
std::vector<double> bidisperse(std::size_t n) {
  std::vector<double> r;
  for (std::size_t k = 0; k < n; ++k) r.push_back(k % 2 ? 1.4 : 1.0);
  return r;
}

// A sinusoidal flow on 40 bins whose sigma_xy balances the drag of particles with l_d:
// phi(y) and a lagging u_x(y) chosen, sigma_xy the exact integral of the drag.
ProfileResult manufactured_profile(double ld) {
  const std::size_t nb = 40;
  const double ly = 40, w = ly / static_cast<double>(nb), kappa = 0.05,
               k = 2 * std::numbers::pi / ly;
  ProfileResult r;
  r.geometry = SlabGeometry{10, ly, 10, nb};
  r.y.resize(nb);
  for (Column* c : {&r.phi, &r.ux}) {
    c->value.resize(nb);
    c->error.assign(nb, 1e-7);
  }
  r.sigma.assign(9 * nb, 0.0);
  r.sigma_err.assign(9 * nb, 1e-7);
  // phi = 0.55 + 0.03 cos(2ky), u_x = 0.8 U: the drag 4.5 phi (u - U) = -0.9 kappa phi sin(ky)
  // integrates to sigma_xy = -(0.9 kappa / ld) int phi sin(ky) dy, in closed form
  for (std::size_t b = 0; b < nb; ++b) {
    const double y = (static_cast<double>(b) + 0.5) * w;
    r.y[b] = y;
    r.phi.value[b] = 0.55 + 0.03 * std::cos(2 * k * y);
    r.ux.value[b] = 0.8 * kappa * std::sin(k * y);
    // int phi sin(ky) = -0.55 cos(ky)/k + 0.015 (cos(ky)/k - cos(3ky)/(3k))
    const double I =
        -0.55 * std::cos(k * y) / k + 0.015 * (std::cos(k * y) / k - std::cos(3 * k * y) / (3 * k));
    r.sigma[9 * b + 1] = -0.9 * kappa / ld * I + 0.2;  // + an offset the fit must absorb
  }
  return r;
}
}  // namespace

TEST(DragLength, Spheres) {
  // equal numbers of radii 1 and 1.4: <a^3>/<a> = (1 + 2.744)/2 / 1.2 = 1.56
  EXPECT_NEAR(drag_length_spheres(bidisperse(1000), 1.0), 1.56, 1e-12);
  EXPECT_NEAR(drag_length_spheres({1.0, 1.0, 1.0}, 1.0), 1.0, 1e-12);
  // units of a: the same radii with a = 2 give half
  EXPECT_NEAR(drag_length_spheres({2.0, 2.8}, 2.0), 1.56, 1e-12);
  EXPECT_THROW(drag_length_spheres({}, 1.0), InputError);
}

TEST(DragLength, Rods) {
  // n_s unit spheres at spacing 1: V = n_s 4pi/3 - (n_s - 1) 5pi/12, drag n_s 6 pi a, so
  // l_d = 3 V / (4 pi n_s) = 1 - 5 (n_s - 1) / (16 n_s)
  EXPECT_NEAR(drag_length_rod(2, 1, 1, 1), 27.0 / 32, 1e-12);  // AR 1.5
  EXPECT_NEAR(drag_length_rod(3, 1, 1, 1), 19.0 / 24, 1e-12);  // AR 2
  EXPECT_NEAR(drag_length_rod(5, 1, 1, 1), 3.0 / 4, 1e-12);    // AR 3
  EXPECT_NEAR(drag_length_rod(1, 1, 1, 1), 1.0, 1e-12);        // one sphere
  // two spheres touching (s = 2a): no overlap, the sphere value
  EXPECT_NEAR(drag_length_rod(2, 1, 2, 1), 1.0, 1e-12);
}

TEST(DragLength, CommonValueOfRuns) {
  auto c = common_drag_length({"a.h5", "b.h5"}, {1.56, 1.56});
  EXPECT_NEAR(c.value, 1.56, 1e-12);
  EXPECT_TRUE(c.warning.empty());
  c = common_drag_length({"a.h5", "b.h5", "c.h5"}, {1.56, std::nan(""), 0.84});
  EXPECT_NEAR(c.value, 1.2, 1e-12);
  EXPECT_NE(c.warning.find("a.h5 1.56"), std::string::npos) << c.warning;
  EXPECT_NE(c.warning.find("c.h5 0.84"), std::string::npos) << c.warning;
  EXPECT_NE(c.source.find("1 without a recorded l_d"), std::string::npos) << c.source;
  EXPECT_TRUE(std::isnan(common_drag_length({"a.h5"}, {std::nan("")}).value));
}

TEST(Balance, ManufacturedBidisperseClosesWithTheDerivedLength) {
  const double ld = drag_length_spheres(bidisperse(1000), 1.0);
  auto r = manufactured_profile(ld);
  r.drag_length = ld;
  const auto U = sinusoidal_flow(r.y, 0.05, 40);
  const auto b = check_balance(r, U);
  // the integrated fit recovers l_d (midpoint rule on 40 bins: ~1e-3)
  EXPECT_NEAR(b.ld_fit, ld, 5e-3 * ld);
  // bin by bin: centred differences of sigma against the drag, O((k w)^2) ~ 0.4 %
  EXPECT_LT(b.rel_residual_derived, 0.01);
  EXPECT_LT(relative_residual(b, ld), 0.01);
  // the paper's l_d = 1 misses the same balance by |1 - 1/1.56| = 36 %
  EXPECT_GT(relative_residual(b, 1.0), 0.3);
  // and a balance built with l_d = 1 is not the bidisperse one
  const auto b1 = check_balance(manufactured_profile(1.0), U);
  EXPECT_NEAR(b1.ld_fit, 1.0, 5e-3);
  EXPECT_GT(relative_residual(b1, ld), 0.3);
}

TEST(Balance, TabulatedFlowInterpolatesPeriodically) {
  const std::vector<double> ty{0, 1, 2, 3}, tu{0, 1, 0, -1};
  const auto U = tabulated_flow({0.5, 2.5, 3.5, 4.5}, ty, tu, 4);
  EXPECT_NEAR(U[0], 0.5, 1e-12);
  EXPECT_NEAR(U[1], -0.5, 1e-12);
  EXPECT_NEAR(U[2], -0.5, 1e-12);  // between y = 3 and the next period's 0
  EXPECT_NEAR(U[3], 0.5, 1e-12);
}

TEST(Balance, RefusesHomogeneousAndUntabulatedFlows) {
  ProfileResult r = manufactured_profile(1.0);
  ProfileRunInfo info;
  info.source = "shear.h5";
  info.homogeneous = true;
  EXPECT_THROW(imposed_flow(r, info, ""), InputError);
  info.homogeneous = false;
  info.flow = "tabulated";
  try {
    imposed_flow(r, info, "");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--table"), std::string::npos) << e.what();
  }
}

// l_d travels from a profile file through the points of `collapse` into its result file.
TEST(DragLength, CarriedFromProfilesIntoTheCollapseResult) {
  auto r = manufactured_profile(1.56);
  const std::size_t nb = r.y.size();
  for (Column* c :
       {&r.n, &r.phi_overlap, &r.gammadot, &r.du, &r.P_local, &r.P, &r.mu, &r.J, &r.theta}) {
    c->value.assign(nb, 0.5);
    c->error.assign(nb, 0.01);
  }
  r.drag_length = drag_length_spheres(bidisperse(10), 1.0);
  ProfileRunInfo info;
  info.flow = "sinusoidal";
  info.kappa = 0.05;
  const auto dir = std::filesystem::temp_directory_path();
  const auto fn = (dir / (std::to_string(::getpid()) + "_densus_ld.profiles.h5")).string();
  write_profiles_h5(fn, r, info);
  const auto set = load_points({fn}, PhiEstimator::overlap);
  ASSERT_EQ(set.drag_length.size(), 1u);
  EXPECT_NEAR(set.drag_length[0], 1.56, 1e-12);
  const auto choice = common_drag_length(set.drag_length_runs, set.drag_length);
  CollapseOutput c;
  c.system = "spheres";
  c.points = set.points;
  c.drag_length = choice.value;
  c.drag_length_source = choice.source;
  const auto cn = (dir / (std::to_string(::getpid()) + "_densus_ld.collapse.h5")).string();
  write_collapse_h5(cn, c);
  const auto back = read_collapse_h5(cn);
  EXPECT_NEAR(back.drag_length, 1.56, 1e-12);
  EXPECT_EQ(back.drag_length_source, "the particles' radii of 1 inhomogeneous run");
  std::filesystem::remove(fn);
  std::filesystem::remove(cn);
}
