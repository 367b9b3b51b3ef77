// predict recovers a manufactured solution: choose phi(y), derive U(y) from the forward model
// with the closure, then solve back for phi(y), P and c from U alone, from uniform phi.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "predict/predict.hpp"
#include "test_relations.hpp"
#include "profiles/drag_length.hpp"

using namespace densus::analysis;

namespace {
using test::relations_for_test;

void manufactured(ClosureMode mode, double amplitude) {
  const Closure cl(relations_for_test(), System::spheres, mode, 0.6);
  const std::size_t n = 64;
  PredictInput in;
  in.ly = 64;
  std::vector<double> phi(n), sign(n);
  for (std::size_t l = 0; l < n; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * in.ly / static_cast<double>(n);
    phi[l] = 0.58 - amplitude * std::cos(4 * std::numbers::pi * y / in.ly);  // max at Ly/4, 3Ly/4
    sign[l] = std::cos(2 * std::numbers::pi * y / in.ly) > 0 ? 1.0 : -1.0;
  }
  double mean = 0;
  for (double p : phi) mean += p / static_cast<double>(n);
  const double P = 2.5, c = 0.0;
  in.U_face = forward_U(phi, sign, P, c, in, cl);
  in.U.resize(n);
  for (std::size_t l = 0; l < n; ++l) in.U[l] = 0.5 * (in.U_face[l] + in.U_face[(l + n - 1) % n]);
  in.sign = sign;
  in.phi_bar = mean;
  const auto r = predict_profiles(in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_NEAR(r.P, P, 1e-6 * P);
  EXPECT_NEAR(r.c, c, 1e-6);
  EXPECT_NEAR(r.net_drag, 0.0, 1e-9);
  for (std::size_t l = 0; l < n; ++l) {
    EXPECT_NEAR(r.phi[l], phi[l], 1e-7) << "bin " << l;
    double J, mu, th;
    cl.eval(phi[l], J, mu, th);
    EXPECT_NEAR(r.J[l], J, 1e-6 * J);
  }
}
}  // namespace

TEST(Predict, ClosureSatisfiesTheRelations) {
  const auto laws = relations_for_test();
  const Closure cl(laws, System::spheres, ClosureMode::f1b, 0.6);
  for (double phi : {0.50, 0.55, 0.60, 0.63}) {
    double J, mu, th;
    ASSERT_TRUE(cl.eval(phi, J, mu, th));
    EXPECT_NEAR(J / th, eval_master(laws[1], phi), 1e-9 * J / th);
    EXPECT_NEAR(std::pow(mu, 1.4) * std::pow(th, 0.6), eval_master(laws[2], J), 1e-9);
    EXPECT_NEAR(J / (std::pow(mu, 1.1) * th), eval_master(laws[3], phi),
                1e-9 * eval_master(laws[3], phi));
  }
  const Closure ca(laws, System::spheres, ClosureMode::f1a, 0.6);
  double J, mu, th;
  ASSERT_TRUE(ca.eval(0.56, J, mu, th));
  EXPECT_NEAR(mu / J, eval_master(laws[0], 0.56), 1e-9 * mu / J);
}

TEST(Predict, RecoversManufacturedSolutionF1b) { manufactured(ClosureMode::f1b, 0.02); }
TEST(Predict, RecoversManufacturedSolutionF1a) { manufactured(ClosureMode::f1a, 0.02); }
TEST(Predict, SinusoidalFlowFromUniformStart) {
  // the paper's set-up: U = kappa sin(2 pi y / Ly); particles must collect where gammadot = 0
  for (auto mode : {ClosureMode::f1a}) {
    const Closure cl(relations_for_test(), System::spheres, mode, 0.6);
    PredictInput in;
    in.ly = 80;
    const std::size_t n = 80;
    for (std::size_t l = 0; l < n; ++l) {
      const double y = (static_cast<double>(l) + 0.5) * in.ly / static_cast<double>(n);
      in.U.push_back(0.05 * std::sin(2 * std::numbers::pi * y / in.ly));
    }
    in.phi_bar = 0.57;
    const auto r = predict_profiles(in, cl);
    EXPECT_LT(r.residual, 1e-9);
    double mean = 0;
    for (double p : r.phi) mean += p / static_cast<double>(n);
    EXPECT_NEAR(mean, 0.57, 1e-10);
    EXPECT_NEAR(r.net_drag, 0.0, 1e-8);
    const auto imax = std::max_element(r.phi.begin(), r.phi.end()) - r.phi.begin();
    const double ymax = r.y[static_cast<std::size_t>(imax)];
    EXPECT_TRUE(std::abs(ymax - 20) < 3 || std::abs(ymax - 60) < 3) << "phi peaks at " << ymax;
    EXPECT_GT(r.phi[20], r.phi[0] + 0.005);  // denser at the stagnation plane than at y = 0
    // rate independence: doubling U doubles P and leaves phi unchanged
    for (double& u : in.U) u *= 2;
    const auto r2 = predict_profiles(in, cl);
    EXPECT_NEAR(r2.P, 2 * r.P, 1e-6 * r.P);
    EXPECT_NEAR(r2.phi[20], r.phi[20], 1e-8);
  }
}

TEST(Predict, FailsClearlyOutsideTheRelations) {
  const Closure cl(relations_for_test(), System::spheres, ClosureMode::f1b, 0.6);
  PredictInput in;
  in.ly = 32;
  in.U.assign(16, 0.0);
  for (std::size_t l = 0; l < 16; ++l)
    in.U[l] = std::sin(2 * std::numbers::pi * (static_cast<double>(l) + 0.5) / 16);
  in.phi_bar = 0.7;
  try {
    predict_profiles(in, cl);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("phi_bar = 0.7 is out of range"), std::string::npos)
        << e.what();
  }
}

TEST(Predict, RmsRelativeError) {
  EXPECT_NEAR(rms_relative_error({1.1, 1.8, 5.0}, {1.0, 2.0, 0.0}), std::sqrt((0.01 + 0.01) / 2),
              1e-12);  // the zero measurement is skipped
  EXPECT_TRUE(std::isnan(rms_relative_error({1.0}, {NAN})));
}

// A bidisperse balance: U made by the forward model with l_d = <a^3>/(a^2 <a>) of equal numbers
// of radii 1 and 1.4 (1.56). Solved with that l_d, predict recovers phi and P; with the paper's
// l_d = 1 the same U gives another solution, off by a clear margin.
TEST(Predict, ManufacturedBidisperseBalanceNeedsTheDerivedLength) {
  std::vector<double> radii;
  for (int k = 0; k < 100; ++k) radii.push_back(k % 2 ? 1.4 : 1.0);
  const double ld = drag_length_spheres(radii, 1.0);
  ASSERT_NEAR(ld, 1.56, 1e-12);
  const Closure cl(relations_for_test(), System::spheres, ClosureMode::f1b, 0.6);
  const std::size_t n = 64;
  PredictInput in;
  in.ly = 64;
  in.drag_length = ld;
  std::vector<double> phi(n), sign(n);
  for (std::size_t l = 0; l < n; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * in.ly / static_cast<double>(n);
    phi[l] = 0.58 - 0.02 * std::cos(4 * std::numbers::pi * y / in.ly);
    sign[l] = std::cos(2 * std::numbers::pi * y / in.ly) > 0 ? 1.0 : -1.0;
  }
  double mean = 0;
  for (double p : phi) mean += p / static_cast<double>(n);
  const double P = 2.5;
  in.U_face = forward_U(phi, sign, P, 0.0, in, cl);
  in.U.resize(n);
  for (std::size_t l = 0; l < n; ++l) in.U[l] = 0.5 * (in.U_face[l] + in.U_face[(l + n - 1) % n]);
  in.sign = sign;
  in.phi_bar = mean;
  auto max_phi_error = [&](const PredictResult& r) {
    double e = 0;
    for (std::size_t l = 0; l < n; ++l) e = std::max(e, std::abs(r.phi[l] - phi[l]));
    return e;
  };
  const auto good = predict_profiles(in, cl);
  EXPECT_LT(good.residual, 1e-9);
  EXPECT_LT(max_phi_error(good), 1e-7);
  EXPECT_NEAR(good.P, P, 1e-6 * P);
  // l_d = 1 converges too, to a profile 70 % of the bump amplitude off, P 40 % high
  in.drag_length = 1.0;
  const auto bad = predict_profiles(in, cl);
  EXPECT_LT(bad.residual, 1e-9);
  EXPECT_GT(max_phi_error(bad), 0.25 * 0.02);
  EXPECT_GT(bad.P / P - 1, 0.2);
}
