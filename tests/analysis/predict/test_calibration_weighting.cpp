// Calibration weights: with an excess of biased points at one end of the phi range, unit weights
// per bin pull the calibrated closure off the truth over the rest of the range; equal weight per
// phi interval recovers it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "collapse_relations.hpp"
#include "predict/calibration_weighting.hpp"
#include "predict/closure_calibration.hpp"
#include "predict/closure_check.hpp"

using namespace densus::analysis;

namespace {
// The truth: the closure calibrated on the committed two-seed spheres set (mu_p 0.2).
struct Truth {
  test::Relations rel;
  CalibrationResult cal;
};

Truth truth() {
  auto spec = paper_spec(System::spheres);
  spec.f2_q = 2 - spec.f2_p;
  Truth t;
  t.rel = test::relations_from(std::string(DENSUS_SMALL_SEEDS_DATA) + "/spheres_mup0.2_points.csv",
                               System::spheres, spec);
  t.cal = calibrate_closure(t.rel.laws, t.rel.set.points, t.rel.sys, ClosureMode::f1b, t.rel.phi_JH,
                            0.005);
  return t;
}

Closure closure_of(const std::vector<LawFit>& laws, const Truth& t, bool largest) {
  Closure c(laws, t.rel.sys, ClosureMode::f1b, t.rel.phi_JH);
  c.set_largest_root(largest);
  return c;
}

// Points on the truth with log-normal noise: a few IH points per 0.01 over phi 0.46-0.60 and
// homogeneous points at 0.47-0.59, then kExcess times as many IH points at phi 0.60-0.62 whose
// J lies a factor e^-kBias below the truth (slow stagnation bins that the closure's form cannot
// follow together with the rest).
constexpr int kExcess = 30;
constexpr double kBias = 1.0, kNoise = 0.1;

std::vector<Point> synthetic(const Closure& truth) {
  std::mt19937 gen(11);
  std::normal_distribution<double> nd;
  std::vector<Point> out;
  auto add = [&](double phi, bool hom, double bias, int set) {
    double J, mu, th;
    if (!truth.eval(phi, J, mu, th)) return;
    Point p;
    p.phi = phi;
    p.homogeneous = hom;
    p.set = set;
    p.J = J * std::exp(-bias + kNoise * nd(gen));
    p.mu = mu * std::exp(kNoise * nd(gen));
    p.theta = th * std::exp(kNoise * nd(gen));
    p.J_err = 0.1 * p.J;
    p.mu_err = 0.1 * p.mu;
    p.theta_err = 0.1 * p.theta;
    p.phi_err = 0.005;
    out.push_back(p);
  };
  for (double phi = 0.47; phi < 0.595; phi += 0.02) add(phi, true, 0, 0);
  for (int k = 0; k < 14; ++k)
    for (int j = 0; j < 3; ++j) add(0.46 + 0.01 * k + 0.003 * j, false, 0, 1 + j);
  for (int k = 0; k < 3 * kExcess; ++k)
    add(0.60 + 0.02 * (k + 0.5) / (3 * kExcess), false, kBias, 4 + k % 3);
  return out;
}

// Largest |ln(closure/truth)| of J and Theta_s over phi 0.46-0.55, away from the biased points.
double miss_in_sheared_range(const Closure& c, const Closure& truth) {
  double w = 0;
  for (double phi = 0.46; phi <= 0.55; phi += 0.005) {
    double J, mu, th, Jt, mut, tht;
    if (!c.eval(phi, J, mu, th) || !truth.eval(phi, Jt, mut, tht)) return INFINITY;
    w = std::max({w, std::abs(std::log(J / Jt)), std::abs(std::log(th / tht))});
  }
  return w;
}
}  // namespace

TEST(ClosureCalibrationWeighting, NamesRoundTrip) {
  for (const auto& n : calibration_weighting_names())
    EXPECT_EQ(calibration_weighting_name(parse_calibration_weighting(n)), n);
  EXPECT_THROW(parse_calibration_weighting("uniform"), InputError);
}

TEST(ClosureCalibrationWeighting, WeightsSumToTheBinsAndShareEachInterval) {
  std::vector<Point> pts;
  for (int k = 0; k < 10; ++k) pts.push_back({0.605, 1e-3, 0.1, 1e-2, 0, 1e-3, 0.01, 1e-3, false});
  pts.push_back({0.501, 0.1, 0.5, 0.1, 0, 0.01, 0.05, 0.01, false});
  pts.push_back({0.50, 0.1, 0.5, 0.1, 0, 0.01, 0.05, 0.01, true});
  const auto b = calibration_points(pts, CalibrationWeighting::bins);
  ASSERT_EQ(b.size(), 11u);  // IH only
  const auto f = calibration_points(pts, CalibrationWeighting::phi_intervals);
  EXPECT_NEAR(f.back().wJ, 11.0 / 2, 1e-12);  // one of two intervals: half of 11
  EXPECT_NEAR(f.front().wJ, 11.0 / 20, 1e-12);
  const auto h = calibration_points(pts, CalibrationWeighting::with_homogeneous);
  ASSERT_EQ(h.size(), 12u);
  EXPECT_NEAR(h.back().wJ, 11.0 / 2, 1e-12);  // the H set weighs as much as the 11 bins
  const auto e = calibration_points(pts, CalibrationWeighting::errors);
  double s = 0;
  for (const auto& w : e) s += w.wJ;
  EXPECT_NEAR(s, 11.0, 1e-9);
  EXPECT_NEAR(e.back().wJ / e.front().wJ, 100, 1e-9);  // relative errors 10 % and 100 %
}

TEST(ClosureCalibrationWeighting, RecoversTheTruthWhereBinsAreBiasedByAnExcessAtOneEnd) {
  const auto t = truth();
  const auto truth_cl = closure_of(t.cal.laws, t, t.cal.largest_root);
  const auto pts = synthetic(truth_cl);
  ASSERT_GT(pts.size(), 60u);
  double miss[4];
  for (auto w : {CalibrationWeighting::bins, CalibrationWeighting::phi_intervals,
                 CalibrationWeighting::with_homogeneous}) {
    const auto cal =
        calibrate_closure(t.cal.laws, pts, t.rel.sys, ClosureMode::f1b, t.rel.phi_JH, 0.005, w);
    EXPECT_EQ(cal.weighting, w);
    miss[static_cast<int>(w)] =
        miss_in_sheared_range(closure_of(cal.laws, t, cal.largest_root), truth_cl);
  }
  const double bins = miss[0], phi_int = miss[1], with_h = miss[3];
  std::cout << "largest |ln(closure/truth)| of J, Theta_s over phi 0.46-0.55: bins " << bins
            << ", phi-intervals " << phi_int << ", with-homogeneous " << with_h << "\n";
  // the excess pulls unit weights off by more than 15 %; equal weight per interval stays within
  // 15 % (the homogeneous points, weighted as much as the bins, do not correct this bias: they
  // do not cover the biased end; printed, not tested)
  EXPECT_GT(bins, std::log(1.15));
  EXPECT_LT(phi_int, std::log(1.15));
  EXPECT_LT(phi_int, bins);
  (void)with_h;
}

TEST(ClosureCalibrationWeighting, IntervalCheckOfTheTruthIsOne) {
  const auto t = truth();
  const auto truth_cl = closure_of(t.cal.laws, t, t.cal.largest_root);
  std::vector<Point> pts;
  for (double phi = 0.46; phi < 0.60; phi += 0.004) {
    Point p;
    p.phi = phi;
    ASSERT_TRUE(truth_cl.eval(phi, p.J, p.mu, p.theta));
    p.homogeneous = false;
    pts.push_back(p);
  }
  const auto c = closure_interval_check(truth_cl, pts, 0.59);
  ASSERT_EQ(c.size(), 7u);
  for (const auto& i : c) {
    EXPECT_NEAR(i.rJ, 1, 1e-9);
    EXPECT_NEAR(i.rtheta, 1, 1e-9);
    EXPECT_EQ(i.flowing, i.phi_lo + 0.01 < 0.59);
  }
  EXPECT_NEAR(worst_flowing_ratio(c), 1, 1e-9);
  EXPECT_NE(interval_check_text(c).find("largest miss a factor 1"), std::string::npos);
}

TEST(ClosureCalibrationWeighting, AFixedJammingPointStaysWhereItWasPut) {
  // F1b's and F3's phi_J^IH fixed below the densest IH bin (as collapse/predict --phi-JIH do):
  // the calibration must not move them back above the data, as it does with fitted ones
  const auto t = truth();
  double densest = 0;
  for (const auto& p : t.rel.set.points)
    if (!p.homogeneous) densest = std::max(densest, p.phi);
  const double x = densest - 0.005;
  auto fixed = t.rel.laws;
  for (auto& l : fixed)
    if (l.name == "F1b" || l.name == "F3") {
      l.value[2] = x;
      l.error[2] = 0;
      l.message += "; phi_J^IH fixed at " + std::to_string(x);
    }
  const auto cal =
      calibrate_closure(fixed, t.rel.set.points, t.rel.sys, ClosureMode::f1b, t.rel.phi_JH, 0.005);
  for (const auto& l : cal.laws)
    if (l.name == "F1b" || l.name == "F3") {
      EXPECT_EQ(l.value[2], x) << l.name;
    }
  for (const auto& l : t.cal.laws)  // fitted: kept above the densest bin
    if (l.name == "F1b" || l.name == "F3") {
      EXPECT_GT(l.value[2], densest) << l.name;
    }
}
