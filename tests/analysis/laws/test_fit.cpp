// The homogeneous laws recover planted parameters within their reported uncertainties.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "laws/fit_laws.hpp"

using namespace densus::analysis;

namespace {
std::vector<Point> planted(unsigned seed, double noise, bool with_errors) {
  // mu = 0.35 + 1.1 J^0.45, phi = 0.58 - 0.9 J^0.5, Theta = 2.0 J^0.7 (=> phi(Theta) law too)
  std::mt19937 gen(seed);
  std::normal_distribution<double> N(0, 1);
  std::vector<Point> pts;
  for (int k = 0; k < 25; ++k) {
    const double J = std::pow(10.0, -4 + 3.0 * k / 24);
    Point p;
    p.J = J;
    const double th = 2.0 * std::pow(J, 0.7);
    p.mu = (0.35 + 1.1 * std::pow(J, 0.45)) * (1 + noise * N(gen));
    p.theta = th * (1 + noise * N(gen));
    p.phi = 0.58 - 0.9 * std::pow(J, 0.5) + 0.2 * noise * N(gen);
    if (with_errors) {
      p.J_err = 1e-12;
      p.mu_err = noise * (0.35 + 1.1 * std::pow(J, 0.45));
      p.theta_err = noise * th;
      p.phi_err = 0.2 * noise;
    }
    pts.push_back(p);
  }
  return pts;
}
void expect_within(const LawFit& f, std::size_t k, double truth, double nsigma = 3.5) {
  EXPECT_TRUE(f.converged) << f.message;
  EXPECT_GT(f.error[k], 0);
  EXPECT_LT(std::abs(f.value[k] - truth), nsigma * f.error[k])
      << f.name << " " << f.names[k] << " = " << f.value[k] << " +- " << f.error[k] << ", planted "
      << truth;
}
}  // namespace

TEST(Fit, RecoversPlantedParametersWeighted) {
  const auto pts = planted(9, 0.01, true);
  const auto fits = fit_homogeneous_laws(pts, true);
  ASSERT_EQ(fits.size(), 4u);
  expect_within(fits[0], 0, 0.35);
  expect_within(fits[0], 1, 1.1);
  expect_within(fits[0], 2, 0.45);
  expect_within(fits[1], 0, 0.58);
  expect_within(fits[1], 1, 0.9);
  expect_within(fits[1], 2, 0.5);
  expect_within(fits[2], 0, 2.0);
  expect_within(fits[2], 1, 0.7);
  // phi = 0.58 - D Theta^delta with D = 0.9 / 2^(0.5/0.7), delta = 0.5/0.7
  expect_within(fits[3], 0, 0.58);
  expect_within(fits[3], 2, 0.5 / 0.7);
  EXPECT_NEAR(fits[0].chi2_red, 1.0, 0.7);
  EXPECT_NEAR(eval_law(fits[2], 0.01), 2.0 * std::pow(0.01, 0.7), 0.05 * 2.0 * std::pow(0.01, 0.7));
}

TEST(Fit, UnweightedErrorsAreScaledByScatterAndCoverTruth) {
  int covered = 0, total = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const auto fits = fit_homogeneous_laws(planted(seed, 0.01, false), false);
    const double truth[3] = {0.35, 1.1, 0.45};
    for (std::size_t k = 0; k < 3; ++k) {
      ++total;
      if (std::abs(fits[0].value[k] - truth[k]) < 2 * fits[0].error[k]) ++covered;
    }
  }
  EXPECT_GE(covered, static_cast<int>(0.85 * total));  // ~95% expected within 2 sigma
}

TEST(Fit, TooFewPointsIsAClearError) {
  auto pts = planted(1, 0.01, true);
  pts.resize(3);
  try {
    fit_homogeneous_laws(pts, true);
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("at least 4"), std::string::npos) << e.what();
  }
}
