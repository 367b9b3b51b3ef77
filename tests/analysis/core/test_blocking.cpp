// Flyvbjerg–Petersen blocking and MSER-5 steady-state detection on series with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/block_average.hpp"
#include "core/steady_state.hpp"

using namespace densus::analysis;

TEST(Blocking, CorrelatedSeriesErrorMatchesTheory) {
  // AR(1): x_t = rho x_{t-1} + e_t, var(e) = 1 -> var(x) = 1/(1-rho^2); the standard error of
  // the mean of T samples is sqrt(var(x) (1+rho)/(1-rho) / T) for T >> correlation time.
  const double rho = 0.9;
  const std::size_t T = 1 << 18;
  std::mt19937 gen(42);
  std::normal_distribution<double> N(0, 1);
  BlockingAccumulator acc(2);
  double x = 0;
  for (std::size_t t = 0; t < T; ++t) {
    x = rho * x + N(gen);
    const double v[2] = {x, 3.0 + 2 * x};
    acc.push(v);
  }
  const double expected =
      std::sqrt(1 / (1 - rho * rho) * (1 + rho) / (1 - rho) / static_cast<double>(T));
  const auto e = acc.error(0);
  EXPECT_TRUE(e.plateau);
  EXPECT_NEAR(e.error, expected, 0.15 * expected);
  EXPECT_GT(e.error, 3 * acc.level_errors({1, 0})[0]);  // naive error is far too small
  // delta method: f = m1 - 2 m0 is constant (3): zero error
  EXPECT_NEAR(acc.error(std::vector<double>{-2, 1}).error, 0, 1e-9);
  EXPECT_NEAR(acc.mean(1) - 2 * acc.mean(0), 3.0, 1e-9);
}

TEST(SteadyState, MserFindsEndOfTransient) {
  std::mt19937 gen(1);
  std::normal_distribution<double> N(0, 0.05);
  std::vector<double> t, v;
  for (int k = 0; k < 2000; ++k) {
    t.push_back(0.5 * k);
    v.push_back(1.0 + 3.0 * std::exp(-k / 60.0) + N(gen));
  }
  const auto s = mser_start(t, v);
  EXPECT_TRUE(s.reliable);
  EXPECT_GT(s.start_index, 150u);  // transient amplitude 3 e^{-k/60} < noise beyond ~250
  EXPECT_LT(s.start_index, 700u);
  EXPECT_DOUBLE_EQ(s.start_time, t[s.start_index]);
}
