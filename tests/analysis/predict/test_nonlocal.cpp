// The nonlocal Theta_s closure: the operator it inverts, the states it gives, the fit of the
// cooperativity length xi on manufactured profiles with a known xi, the coupled prediction.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"
#include "predict/nonlocal.hpp"
#include "predict/predict.hpp"
#include "test_relations.hpp"

using namespace densus::analysis;

namespace {
using test::relations_for_test;
// (1 - xi^2 D2) f on the periodic bins
std::vector<double> helmholtz(const std::vector<double>& f, double dy, double xi) {
  const std::size_t n = f.size();
  std::vector<double> out(n);
  for (std::size_t l = 0; l < n; ++l)
    out[l] = f[l] - xi * xi * (f[(l + 1) % n] - 2 * f[l] + f[(l + n - 1) % n]) / (dy * dy);
  return out;
}
// a Theta_s profile that is large where the flow shears and small between: the local closure's
std::vector<double> localised(std::size_t n, double ly, double phase = 0) {
  std::vector<double> t(n);
  for (std::size_t l = 0; l < n; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * ly / static_cast<double>(n);
    const double c = std::cos(2 * std::numbers::pi * y / ly + phase);
    t[l] = 1e-4 + 0.02 * std::pow(c * c, 4);
  }
  return t;
}
}  // namespace

TEST(Nonlocal, KernelInvertsTheOperator) {
  const std::size_t n = 40;
  const double dy = 1.0;
  std::vector<double> f(n);
  for (std::size_t l = 0; l < n; ++l) f[l] = 1 + std::sin(0.7 * static_cast<double>(l * l));
  for (double xi : {0.0, 0.5, 2.5, 12.0}) {
    const auto g = nonlocal_apply(nonlocal_kernel(n, dy, xi), f);
    const auto back = helmholtz(g, dy, xi);
    for (std::size_t l = 0; l < n; ++l) EXPECT_NEAR(back[l], f[l], 1e-10) << "xi " << xi;
  }
  // a cosine is damped by its eigenvalue; xi = 0 is the identity
  const auto k0 = nonlocal_kernel(n, dy, 0);
  EXPECT_NEAR(k0[0], 1, 1e-12);
  EXPECT_NEAR(k0[1], 0, 1e-12);
  std::vector<double> c(n);
  const double w = 2 * std::numbers::pi * 3 / static_cast<double>(n);
  for (std::size_t l = 0; l < n; ++l) c[l] = std::cos(w * static_cast<double>(l));
  const auto gc = nonlocal_apply(nonlocal_kernel(n, dy, 2.0), c);
  const double lam = 1 + 4.0 * (2 - 2 * std::cos(w));
  for (std::size_t l = 0; l < n; ++l) EXPECT_NEAR(gc[l], c[l] / lam, 1e-12);
}

TEST(Nonlocal, StatesKeepF1bAndF3AtEachPhi) {
  // J/Theta_s^s and J/(mu^r Theta_s) are functions of phi: unchanged by the nonlocal Theta_s
  const std::size_t n = 16;
  auto th = localised(n, 16.0);
  std::vector<double> J(n), mu(n);
  for (std::size_t l = 0; l < n; ++l)
    J[l] = 0.3 * th[l], mu[l] = 0.1 + 0.01 * static_cast<double>(l);
  const auto J0 = J, mu0 = mu, th0 = th;
  const double s = 1.2, r = 1.1;
  ASSERT_TRUE(nonlocal_states(nonlocal_kernel(n, 1.0, 2.0), s, r, J, mu, th));
  for (std::size_t l = 0; l < n; ++l) {
    EXPECT_NEAR(J[l] / std::pow(th[l], s), J0[l] / std::pow(th0[l], s), 1e-9 * J[l]);
    EXPECT_NEAR(J[l] / (std::pow(mu[l], r) * th[l]), J0[l] / (std::pow(mu0[l], r) * th0[l]),
                1e-9 * J[l] / (std::pow(mu[l], r) * th[l]));
  }
  EXPECT_GT(th[n / 4], 5 * th0[n / 4]);  // spread into the quiet bins
  std::vector<double> bad = th0;
  bad[3] = 0;
  EXPECT_FALSE(nonlocal_states(nonlocal_kernel(n, 1.0, 2.0), s, r, J, mu, bad));
}

TEST(Nonlocal, FitRecoversAKnownXi) {
  // manufactured: measured = G(xi_true) local, times a fixed-pattern 5 % "noise"; the fit of
  // xi must find xi_true (with xi ignored it would stay at 0)
  const std::size_t n = 40;
  const double ly = 40, dy = ly / static_cast<double>(n);
  std::vector<XiRun> runs;
  const double truth[2] = {2.0, 3.0};
  for (int k = 0; k < 2; ++k) {
    XiRun r;
    r.dy = dy;
    r.theta_local = localised(n, ly, 0.3 * k);
    r.theta_measured = nonlocal_apply(nonlocal_kernel(n, dy, truth[k]), r.theta_local);
    for (std::size_t l = 0; l < n; ++l)
      r.theta_measured[l] *= std::exp(0.05 * std::sin(1.3 * static_cast<double>(l + 7 * k)));
    runs.push_back(r);
  }
  for (int k = 0; k < 2; ++k) {
    const auto one = fit_cooperativity_length({runs[static_cast<std::size_t>(k)]}, 10);
    EXPECT_NEAR(one.xi, truth[k], 0.15) << "run " << k;
    EXPECT_GT(one.error, 0);
    EXPECT_LT(one.error, 0.3);
    EXPECT_LT(one.rms, 0.06);
    EXPECT_GT(one.rms_local, 1.0);
  }
  const auto both = fit_cooperativity_length(runs, 10);
  EXPECT_GT(both.xi, 2.0);
  EXPECT_LT(both.xi, 3.0);
  ASSERT_EQ(both.per_run.size(), 2u);
  EXPECT_NEAR(both.per_run[0], 2.0, 0.15);
  EXPECT_NEAR(both.per_run[1], 3.0, 0.15);
  EXPECT_GE(both.error, 0.3);  // at least the spread of the runs' own xi over sqrt(2)
  EXPECT_EQ(both.bins, 2 * n);
}

TEST(Nonlocal, FitWithJammedBinsComparesTheSameBinsAtEveryXi) {
  // bins without a local Theta_s (at or above the jamming point: 0) only receive agitation from
  // their neighbours; scored at xi = 0 they would drop out and make xi = 0 look best
  const std::size_t n = 40;
  const double ly = 40, dy = 1, xi_true = 1.5;
  XiRun r;
  r.dy = dy;
  r.theta_local = localised(n, ly);
  for (std::size_t l : {9u, 10u, 29u, 30u}) r.theta_local[l] = 0;
  r.theta_measured = nonlocal_apply(nonlocal_kernel(n, dy, xi_true), r.theta_local);
  const auto fit = fit_cooperativity_length({r}, 10);
  EXPECT_NEAR(fit.xi, xi_true, 0.05);
  EXPECT_EQ(fit.bins, n - 4);
  EXPECT_LT(fit.rms, 1e-3);
}

TEST(Nonlocal, BadInputIsAClearError) {
  try {
    nonlocal_kernel(10, 1.0, -0.5);
    FAIL() << "negative xi accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("xi"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fit_cooperativity_length({}, 5), InputError);
  EXPECT_THROW(fit_cooperativity_length({XiRun{}}, 5), InputError);
  const Closure cl(relations_for_test(), System::spheres, ClosureMode::f1b, 0.6);
  PredictInput in;
  in.ly = 40;
  for (std::size_t l = 0; l < 40; ++l)
    in.U.push_back(0.05 * std::sin(2 * std::numbers::pi * (static_cast<double>(l) + 0.5) / 40));
  in.phi_bar = 0.57;
  in.xi = -1;
  try {
    predict_profiles(in, cl);
    FAIL() << "negative xi accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--xi"), std::string::npos) << e.what();
  }
}

TEST(Nonlocal, PredictionSolvesTheCoupledSystem) {
  const Closure cl(relations_for_test(), System::spheres, ClosureMode::f1a, 0.6);
  PredictInput in;
  in.ly = 40;
  const std::size_t n = 40;
  for (std::size_t l = 0; l < n; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * in.ly / static_cast<double>(n);
    in.U.push_back(0.05 * std::sin(2 * std::numbers::pi * y / in.ly));
  }
  in.phi_bar = 0.57;
  const auto loc = predict_profiles(in, cl);
  in.xi = 3;
  const auto nl = predict_profiles(in, cl);
  EXPECT_LT(nl.residual, 1e-9);
  EXPECT_NEAR(nl.net_drag, 0, 1e-8);
  double mean = 0;
  for (double p : nl.phi) mean += p / static_cast<double>(n);
  EXPECT_NEAR(mean, 0.57, 1e-10);
  // Theta_s solves the nonlocal equation with the closure's local Theta_s at the solved phi,
  // and J, mu follow from it through F1b and F3 (s = 1: J / Theta_s and mu as at that phi)
  std::vector<double> th_loc(n);
  for (std::size_t l = 0; l < n; ++l) {
    double J, mu, th;
    ASSERT_TRUE(cl.eval(nl.phi[l], J, mu, th));
    th_loc[l] = th;
    EXPECT_NEAR(nl.J[l] / nl.theta[l], J / th, 1e-8 * J / th);
    EXPECT_NEAR(nl.mu[l], mu, 1e-8 * mu);
  }
  const auto back = helmholtz(nl.theta, in.ly / static_cast<double>(n), in.xi);
  for (std::size_t l = 0; l < n; ++l) EXPECT_NEAR(back[l], th_loc[l], 1e-9 * th_loc[l]);
  // fluctuations spread from where Theta_s is large to where it is small: the least agitated
  // bin gains, the most agitated loses
  const auto [lmin, lmax] = std::minmax_element(loc.theta.begin(), loc.theta.end());
  const auto [nmin, nmax] = std::minmax_element(nl.theta.begin(), nl.theta.end());
  EXPECT_GT(*nmin, 1.2 * *lmin);
  EXPECT_LT(*nmax, *lmax);
  // xi = 0 is the local closure
  in.xi = 0;
  const auto again = predict_profiles(in, cl);
  EXPECT_EQ(again.phi, loc.phi);
}
