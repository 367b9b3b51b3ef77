// Predictions on the reduced-scale study with two seeds per state point (results/small of
// workflow/config/small.yaml after the seed average: spheres 10 x 40 x 10, rods 8 x 32 x 8, bins
// of width a): the collapse's state points as `collapse` wrote them (per seed, overlap phi;
// tests/analysis/data/small_seeds/*_points.csv) and the seed-averaged profiles of the runs the
// tests predict. Each test pins one diagnosed cause (docs/predict.md §8):
//   - the closure misses its own IH points by a factor ~4 in J: that is the data's floor, the
//     scatter of J at given phi between runs, not a defect of the closure;
//   - F2's slopes straddling or grazing the F1b closure's coefficient (det_k <= 0) fold or
//     flatten J(phi): the calibration keeps them above the invertible bound (rods: the held-out
//     Kolmogorov run's J error 1.18 -> 0.16);
//   - the calibrated closure's J rose towards the jamming point (spheres mu_p 0.2, paper
//     weights: from 1.7e-4 at phi 0.675 to 4e16), so the nearly jammed run (phi_bar 0.60) did not
//     converge: the calibration now keeps J(phi) falling;
//   - the held-out two-harmonic run (phi_bar 0.575) has no solution on bins of width a (the
//     continuation stalls at lambda 0.88) and one on bins of 2a: refused, saying so.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "collapse_relations.hpp"
#include "core/error.hpp"
#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "measured_run.hpp"
#include "predict/closure_calibration.hpp"
#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"
#include "profiles/profile_io.hpp"

using namespace densus::analysis;

namespace {
const std::string dir = DENSUS_SMALL_SEEDS_DATA;
using test::calibrated;
using test::law;
using test::Relations;

// as `collapse` with the paper's weights: phi_J^H from the homogeneous points, then the master
// curves
Relations relations_of(const std::string& name, System sys) {
  return test::relations_from(dir + "/" + name + "_points.csv", sys, paper_spec(sys));
}

std::vector<double> measured_J(const std::string& file) {
  ProfileResult m;
  ProfileRunInfo info;
  read_profiles_h5(dir + "/" + file, m, info);
  return m.J.value;
}
}  // namespace

TEST(PredictSmallSeeds, TheCollapseIsReproducedFromTheCommittedPoints) {
  // the tests below stand on the study's master curves: F2's slopes as collapse.txt gives them
  const auto sph = relations_of("spheres_mup0.2", System::spheres);
  EXPECT_NEAR(law(sph.laws, "F2").value[3], 0.616912, 1e-4);  // alpha_3 against q = 0.6
  const auto rods = relations_of("rods_ar1.5", System::rods);
  EXPECT_NEAR(law(rods.laws, "F2").value[2], 0.764, 2e-3);  // alpha_2 against q = 0.8
}

TEST(PredictSmallSeeds, ClosureMissIsTheDataFloor) {
  // J at given phi differs between runs by a factor ~4: no function of phi does better, so the
  // calibrated closure's factor 4.3 is the data's, not a defect of the fit
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto floor = phi_function_floor(rel.set.points);
  EXPECT_NEAR(floor.rms_lnJ, 1.41, 0.05);
  EXPECT_NEAR(floor.rms_lntheta, 1.22, 0.05);
  CalibrationResult cal;
  calibrated(rel, ClosureMode::automatic, 0.575, &cal);
  EXPECT_GT(cal.after.rms_lnJ, floor.rms_lnJ);
  EXPECT_LT(cal.after.rms_lnJ, 1.1 * floor.rms_lnJ);
  // and the floor is zero for points on a function of phi
  std::vector<Point> exact = rel.set.points;
  for (auto& p : exact) p.J = p.mu = p.theta = std::exp(-10 * p.phi);
  EXPECT_LT(phi_function_floor(exact, 1e-6).rms_lnJ, 1e-12);
}

TEST(PredictSmallSeeds, F2SlopesKeepTheF1bClosureInvertible) {
  // rods, paper weights: alpha_2 = alpha_3 = 0.764 +- 0.093 lies below q = 0.8, det < 0: the F1b
  // closure folded at J_hi. The bound puts the slopes where J ~ (phi_J - phi)^20 at most
  const auto rel = relations_of("rods_ar1.5", System::rods);
  const double bound = f1b_closure_slope_min(rel.laws);
  EXPECT_NEAR(bound, 0.8 + (1.2 - 0.5 * 0.8) * 2.4 / (kMaxJammingExponent * 0.5), 1e-9);
  CalibrationResult cal;
  calibrated(rel, ClosureMode::automatic, 0.58, &cal);
  const auto& f2 = law(cal.laws, "F2");
  for (int k = 1; k <= 3; ++k) EXPECT_GT(f2.value[k], bound) << "alpha_" << k;
}

TEST(PredictSmallSeeds, RodsHeldOutKolmogorovPredictsJ) {
  // the held-out rods run: with the folded closure J was off by RMS 118 % (Theta_s 56 %, P -8 %);
  // with the invertible one 16 % (19 %, +1 %)
  const auto rel = relations_of("rods_ar1.5", System::rods);
  const auto run = test::measured_run(dir + "/rods_KOL_phi0.580_k0.048.h5");
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_LT(rms_relative_error(r.J, measured_J("rods_KOL_phi0.580_k0.048.h5")), 0.3);
  EXPECT_NEAR(r.P / run.P, 1.0, 0.15);
}

TEST(PredictSmallSeeds, CalibratedClosureFallsTowardsTheJammingPoint) {
  // spheres mu_p 0.2, paper weights: fitted to the IH points alone, the calibration ran F2's
  // slopes to 0.90, 0.88, 0.91 with F3's jamming point on F1b's, and the closure's J rose from
  // 1.7e-4 at phi 0.675 to 4e16 at the jamming point
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  for (const auto mode : {ClosureMode::automatic, ClosureMode::f1b}) {
    const auto cl = calibrated(rel, mode, 0.6);
    double prev = std::nan(""), worst = 0;
    for (int k = 0; k <= 400; ++k) {
      const double x = 0.6 + (cl.phi_max() - 0.6) * (1e-4 + (1 - 2e-4) * k / 400.0);
      double J, mu, th;
      ASSERT_TRUE(cl.eval(x, J, mu, th)) << x;
      if (std::isfinite(prev)) worst = std::max(worst, std::log(J) - prev);
      prev = std::log(J);
    }
    EXPECT_LT(worst, 0.1);  // at most a 10 % rise between neighbours
    EXPECT_LT(std::exp(prev), 1e-6);
  }
}

TEST(PredictSmallSeeds, NearlyJammedRunConverges) {
  // in-sample phi_bar 0.60 (paper weights): no convergence before (max residual 0.0087)
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto run = test::measured_run(dir + "/IH_phi0.600.h5");
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  const auto v = physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P);
  EXPECT_TRUE(v.empty()) << v.front();
}

TEST(PredictSmallSeeds, CalibrationIsStableUnderSmallChangesOfTheMasterCurves) {
  // the master curves refitted from a CSV differ from `collapse`'s by ~1e-5; on the rods at
  // phi_bar 0.61 that once moved the prediction's P error from -5 % to +37 % (another local
  // optimum of the calibration). Every fitted value moved by a relative 1e-5 here
  for (const char* name : {"rods_IH_phi0.610.h5", "rods_KOL_phi0.580_k0.048.h5"}) {
    const auto rel = relations_of("rods_ar1.5", System::rods);
    const auto run = test::measured_run(dir + "/" + name);
    auto moved = rel;
    for (auto& l : moved.laws)
      for (auto& v : l.value) v *= 1 + 1e-5;
    const auto r0 =
        predict_profiles(run.in, calibrated(rel, ClosureMode::automatic, run.in.phi_bar));
    const auto r1 =
        predict_profiles(run.in, calibrated(moved, ClosureMode::automatic, run.in.phi_bar));
    EXPECT_NEAR(r1.P / r0.P, 1.0, 0.02) << name;
  }
}
