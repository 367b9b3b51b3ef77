// The collapse optimiser recovers planted weights; master curves recover planted parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "laws/master_curves.hpp"

using namespace densus::analysis;

namespace {
double F2(double J) {  // continuous: slopes 1.0, 0.8, 0.5 with breaks 1e-2 and 5e-4
  const double l = std::log(J), lhi = std::log(1e-2), llo = std::log(5e-4);
  const double c1 = -3.0;
  if (l > lhi) return std::exp(c1 + 1.0 * (l - lhi));
  if (l > llo) return std::exp(c1 + 0.8 * (l - lhi));
  return std::exp(c1 + 0.8 * (llo - lhi) + 0.5 * (l - llo));
}
double F3(double phi) {
  const double d = (0.64 - phi) * (0.64 - phi);
  return 5.0 * phi * phi * phi * 300 * d / (1 + 300 * d);
}

// Six data sets; within each, Theta_s follows its own power of J (different per set), and mu
// then follows from the planted relation mu^p Theta^(2-p) = F2(J).
std::vector<Point> planted_f2(double p, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> N(0, 1);
  std::vector<Point> pts;
  for (int s = 0; s < 6; ++s) {
    const double g = 0.5 + 0.4 * s, gam = 0.55 + 0.06 * s;
    for (int k = 0; k < 30; ++k) {
      Point q;
      q.J = std::pow(10.0, -4.5 + 3.5 * (k + 0.37 * s) / 30);
      q.theta = g * std::pow(q.J, gam) * (1 + 0.01 * N(gen));
      q.mu = std::pow(F2(q.J) / std::pow(q.theta, 2 - p), 1 / p) * (1 + 0.01 * N(gen));
      q.phi = 0.6;
      q.J_err = 1e-3 * q.J;
      q.mu_err = 0.01 * q.mu;
      q.theta_err = 0.01 * q.theta;
      q.phi_err = 1e-3;
      q.set = s;
      q.homogeneous = s == 0;
      pts.push_back(q);
    }
  }
  return pts;
}

std::vector<Point> planted_f3(double r, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> N(0, 1);
  std::vector<Point> pts;
  for (int s = 0; s < 6; ++s) {
    for (int k = 0; k < 30; ++k) {
      Point q;
      q.phi = 0.50 + 0.12 * (k + 0.3 * s) / 30;
      q.mu = (0.2 + 0.1 * s) * std::pow(q.phi / 0.5, 4.0 + 3 * s);
      q.theta = 0.01 * (1 + s) * std::pow(0.65 - q.phi, 1.0 + 0.3 * s);
      q.J = F3(q.phi) * std::pow(q.mu, r) * q.theta * (1 + 0.01 * N(gen));
      q.J_err = 0.01 * q.J;
      q.mu_err = 1e-3 * q.mu;
      q.theta_err = 1e-3 * q.theta;
      q.phi_err = 1e-4;
      q.set = s;
      q.homogeneous = s == 0;
      pts.push_back(q);
    }
  }
  return pts;
}
}  // namespace

TEST(Collapse, QualityIsSmallForAPerfectCollapse) {
  CollapseData d;
  for (int s = 0; s < 3; ++s)
    for (int k = 0; k < 20; ++k) {
      const double x = 0.1 * k + 0.03 * s;
      d.x.push_back(x);
      d.y.push_back(std::sin(x));
      d.dy.push_back(0.01);
      d.set.push_back(s);
    }
  std::size_t used = 0;
  EXPECT_LT(quality_hh(d, &used), 0.2);
  EXPECT_GT(used, 40u);
  for (std::size_t i = 0; i < d.y.size(); ++i) d.y[i] += 0.1 * d.set[i];  // offset sets
  EXPECT_GT(quality_hh(d), 20.0);
}

TEST(Collapse, OptimiserRecoversPlantedF2Weight) {
  const double p0 = 1.25;
  const auto pts = planted_f2(p0, 3);
  const auto rel = relations(paper_spec(System::spheres));
  const auto r = optimise_relation(rel[0], pts, 20);
  EXPECT_EQ(r.relation, "F2");
  EXPECT_NEAR(r.optimum, p0, 0.03);
  EXPECT_LE(r.lo_S1, p0);
  EXPECT_GE(r.hi_S1, p0);
  EXPECT_LT(r.S_min, r.S_paper);  // paper's 1.4 is worse than the planted 1.25
  EXPECT_LT(r.bootstrap_sd, 0.05);
  EXPECT_GT(r.bootstrap_sd, 0.0);
}

TEST(Collapse, OptimiserRecoversPlantedF3Weight) {
  const double r0 = 0.8;
  const auto pts = planted_f3(r0, 5);
  const auto rel = relations(paper_spec(System::spheres));
  const auto r = optimise_relation(rel[1], pts, 0);
  EXPECT_EQ(r.relation, "F3");
  EXPECT_NEAR(r.optimum, r0, 0.03);
  EXPECT_LE(r.lo_S1, r0);
  EXPECT_GE(r.hi_S1, r0);
}

TEST(Collapse, MasterCurvesRecoverPlantedParameters) {
  auto spec = paper_spec(System::spheres);
  spec.f2_p = 1.25;
  spec.f2_q = 0.75;
  const auto fits = fit_master_curves(planted_f2(1.25, 7), spec, std::nan(""));
  const LawFit* f2 = nullptr;
  for (const auto& f : fits)
    if (f.name == "F2") f2 = &f;
  ASSERT_NE(f2, nullptr);
  const double truth[4] = {-3.0, 1.0, 0.8, 0.5};
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_LT(std::abs(f2->value[k] - truth[k]), 4 * f2->error[k] + 1e-3)
        << f2->names[k] << " = " << f2->value[k] << " +- " << f2->error[k];
  EXPECT_NEAR(eval_master(*f2, 1e-3), F2(1e-3), 0.02 * F2(1e-3));

  spec.f3_r = 0.8;
  const auto fits3 = fit_master_curves(planted_f3(0.8, 8), spec, std::nan(""));
  for (const auto& f : fits3)
    if (f.name == "F3") {
      EXPECT_NEAR(f.value[2], 0.64, 3 * f.error[2] + 2e-3);
      EXPECT_NEAR(std::exp(f.value[0]), 5.0, 0.1);
      EXPECT_NEAR(eval_master(f, 0.58), F3(0.58), 0.02 * F3(0.58));
    }
}
