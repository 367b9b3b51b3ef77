// Predictions on the first reduced-scale study (results/small_v1 of workflow/config/small.yaml): the
// collapse's state points (tests/analysis/data/small_v1/*_points.csv, as `collapse` read them
// from the profiles) and the measured profiles of the runs predicted here. Each test pins one
// diagnosed cause of a failed prediction:
//   the rods' closure J(phi) was flat (ill-conditioned inversion of F1b, F2, F3) until the
//   master curves are calibrated together on the IH points;
//   the auto blend let F1a's jamming point (just above phi_J^H) pull J to zero inside the blend;
//   the held-out runs (Kolmogorov, two-harmonic) converge with the paper's weights;
//   with the optimised weights the solution leaves the data's Theta_s range and is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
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
const std::string dir = DENSUS_SMALL_V1_DATA;

struct Relations {
  PointSet set;
  double phi_JH = std::nan("");
  std::vector<LawFit> laws;
  System sys = System::spheres;
};

// as `collapse`: phi_J^H from the homogeneous points, master curves with the given weights
Relations relations_of(const std::string& name, System sys, bool optimum = false) {
  Relations r;
  r.sys = sys;
  r.set = load_points({dir + "/" + name + "_points.csv"}, PhiEstimator::overlap);
  const auto hom = r.set.homogeneous();
  r.phi_JH = fit_homogeneous_laws(hom, true)[1].value[0];
  auto spec = paper_spec(sys);
  if (optimum) {  // the optimised weights `collapse` found on these points (spheres, mu_p 0.2)
    spec.f2_p = 1.562578125;
    spec.f2_q = 2 - spec.f2_p;
    spec.f3_r = 0.4563378906;
    spec.f1b_s = 1.110742188;
  }
  r.laws = fit_master_curves(r.set.points, spec, r.phi_JH);
  return r;
}

using Run = test::MeasuredRun;

// sinusoidal U of a measured run, or the two-harmonic flow of the held-out run
Run run_of(const std::string& file, bool two_harmonic = false) {
  return two_harmonic ? test::measured_run(dir + "/" + file, 0.026, 0.006)
                      : test::measured_run(dir + "/" + file);
}

Closure closure_of(const Relations& rel, const std::vector<LawFit>& laws, ClosureMode mode,
                   bool largest_root, double phi_bar) {
  Closure cl(laws, rel.sys, mode, rel.phi_JH);
  cl.set_largest_root(largest_root);
  cl.restrict_to_data(data_range(rel.set.points).phi_lo, phi_bar);
  return cl;
}

Closure calibrated(const Relations& rel, ClosureMode mode, double phi_bar,
                   CalibrationResult* out = nullptr) {
  const auto cal = calibrate_closure(rel.laws, rel.set.points, rel.sys, mode, rel.phi_JH, 0.005);
  if (out) *out = cal;
  return closure_of(rel, cal.laws, mode, cal.largest_root, phi_bar);
}

double J_at(const Closure& cl, double phi) {
  double J, mu, th;
  return cl.eval(phi, J, mu, th) ? J : std::nan("");
}
}  // namespace

TEST(PredictSmallV1, RodsClosureIsFlatUntilCalibrated) {
  const auto rel = relations_of("rods_ar1.5", System::rods);
  const auto run = run_of("rods_IH_phi0.580.h5");
  Closure raw(rel.laws, System::rods, ClosureMode::f1b, rel.phi_JH);
  choose_root_rule(raw, rel.set.points);
  // the data's J falls from ~0.2 (phi 0.44) to ~0.005 (phi 0.66); the closure's did not
  EXPECT_LT(J_at(raw, 0.44) / J_at(raw, 0.66), 4.0);
  CalibrationResult cal;
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar, &cal);
  EXPECT_GT(J_at(cl, 0.44) / J_at(cl, 0.66), 10.0);
  EXPECT_LT(cal.after.rms_lnJ, cal.before.rms_lnJ - 0.2);  // measured 1.24 -> 0.90
  EXPECT_LT(cal.after.rms_lntheta, cal.before.rms_lntheta);
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_TRUE(physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P).empty());
  EXPECT_NEAR(r.P / run.P, 1.0, 0.2);  // measured: 4 % high
  // uncalibrated, the balance has no solution: J cannot fall towards the stagnation planes
  auto raw_cl = closure_of(rel, rel.laws, ClosureMode::f1b, raw.largest_root(), run.in.phi_bar);
  try {
    predict_profiles(run.in, raw_cl);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot give the small J of the slowest bins"),
              std::string::npos)
        << e.what();
  }
}

TEST(PredictSmallV1, AutoBlendHandsOverBeforeF1aJams) {
  // F1a_IH's jamming point (0.631) lies just above phi_J^H (0.625): with a logistic blend
  // centred on phi_J^H, F1a still weighed 23 % at its own jamming point and dragged the
  // blended J to zero there, with F1b's J (0.01) beyond; the blend now ends 3 widths before it
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  double phi_J1a = 0;
  for (const auto& l : rel.laws)
    if (l.name == "F1a_IH") phi_J1a = l.value[2];
  ASSERT_GT(phi_J1a, rel.phi_JH);
  ASSERT_LT(phi_J1a, rel.phi_JH + 0.02);
  const Closure cl(rel.laws, System::spheres, ClosureMode::automatic, rel.phi_JH);
  EXPECT_GT(cl.phi_max(), phi_J1a);
  const double J = J_at(cl, phi_J1a);
  EXPECT_GT(J, 1e-4);  // F1b's value, not F1a's zero
  EXPECT_NEAR(J, J_at(Closure(rel.laws, System::spheres, ClosureMode::f1b, rel.phi_JH), phi_J1a),
              1e-12);
}

TEST(PredictSmallV1, HeldOutKolmogorovConvergesWithPaperWeights) {
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto run = run_of("KOL_phi0.580_k0.030.h5");
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_TRUE(physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P).empty());
  EXPECT_NEAR(r.P / run.P, 1.0, 0.35);  // measured: 24 % low
  // migration: denser at the stagnation planes (faces at y = 6, 18) than at the fastest shear
  EXPECT_GT(r.phi[5] + r.phi[17], r.phi[0] + r.phi[11] + 0.05);
  // the paper's start reaches the same solution
  const auto lz = lorentzian_fit(run.in, cl);
  auto in = run.in;
  in.phi_start = lz.phi;
  in.P_start = lz.P;
  in.c_start = lz.c;
  EXPECT_NEAR(predict_profiles(in, cl).P, r.P, 1e-6 * r.P);
}

TEST(PredictSmallV1, HeldOutTwoHarmonicConvergesWithPaperWeights) {
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto run = run_of("TH_phi0.560_k0.026_0.006.h5", true);
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_TRUE(physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P).empty());
  EXPECT_NEAR(r.P / run.P, 1.0, 0.5);  // measured: 34 % high
}

TEST(PredictSmallV1, OptimisedWeightsConvergeOnceTheUnplacedJammingPointsAreMoved) {
  // with r = 0.46 the collapse puts phi_J^IH at 1.04 (F1b) and 0.78 (F3): the closure then
  // reaches the small J of the stagnation bins only through Theta_s -> 0, at phi 0.69 with
  // Theta_s = 3.5e-5, a decade below every measured Theta_s (3.9e-4), and the solution was
  // refused. Calibration now starts such jamming points just above the densest IH bin
  // (0.671): the held-out run converges to a physical state
  const auto rel = relations_of("spheres_mup0.2", System::spheres, true);
  const auto run = run_of("KOL_phi0.580_k0.030.h5");
  CalibrationResult cal;
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar, &cal);
  EXPECT_NE(cal.message.find("F3 phi_J^IH, unconstrained in the collapse"), std::string::npos)
      << cal.message;
  for (const auto& l : cal.laws)
    if (l.name == "F3" || l.name == "F1b") {
      EXPECT_LT(l.value[2], 0.72) << l.name;
    }
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  const auto v = physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P);
  EXPECT_TRUE(v.empty()) << v.front();
  EXPECT_NEAR(r.P / run.P, 1.0, 0.3);  // measured: 19 % low
  // the state it used to reach (Theta_s a decade below the data) is refused, naming Theta_s
  auto low = r;
  for (double& t : low.theta) t *= 0.05;
  const auto w = physical_violations(low, data_range(rel.set.points), cl.phi_max(), run.P);
  ASSERT_FALSE(w.empty());
  EXPECT_NE(w.front().find("Theta_s of the prediction"), std::string::npos) << w.front();
}

TEST(PredictSmallV1, CovarianceBandsBracketTheHeldOutPrediction) {
  // bootstrap refits of the master curves solved for 15 of 40 replicas here (each refit brings
  // its own closure quirks) and gave a P band that missed the central P; draws from the
  // calibration's covariance stay near the central closure
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto run = run_of("KOL_phi0.580_k0.030.h5");
  CalibrationResult cal;
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar, &cal);
  const auto r = predict_profiles(run.in, cl);
  const auto b = prediction_bands_cov(cal, rel.set.points, System::spheres, ClosureMode::automatic,
                                      rel.phi_JH, 0.005, run.in, r, 20);
  EXPECT_EQ(b.n_requested, 20u);
  // 12 of 20 since the calibration keeps F2's slopes above the F1b closure's invertible bound
  // (alpha_2, alpha_3 here), drawn in ln(alpha - bound): 14 before
  EXPECT_GE(b.n_ok, 12u) << b.note;
  EXPECT_LT(b.P_lo, r.P);
  EXPECT_GT(b.P_hi, r.P);
  for (std::size_t l = 0; l < r.phi.size(); ++l) EXPECT_LT(b.phi_lo[l], b.phi_hi[l]);
  // the band is skewed: the densest bins sit near the smallest jamming point of the closure's
  // relations, and a draw moves min(phi_J of F1b, F3) down more often than up
  EXPECT_GT(b.phi_hi[5] - b.phi_lo[5], 0.01);
  EXPECT_GT(r.phi[5], b.phi_lo[5]);
}

TEST(PredictSmallV1, LorentzianStartSolvesWhereTheContinuationStalls) {
  // spheres at mu_p 0.5, phi_bar 0.56, paper weights: from uniform phi the continuation stalls
  // (max |residual| ~0.15); the paper's guess reaches the solution, so `predict` falls back to it
  const auto rel = relations_of("spheres_mup0.5", System::spheres);
  const auto run = run_of("mup0.5_IH_phi0.560.h5");
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  EXPECT_THROW(predict_profiles(run.in, cl), InputError);
  const auto lz = lorentzian_fit(run.in, cl);
  auto in = run.in;
  in.phi_start = lz.phi;
  in.P_start = lz.P;
  in.c_start = lz.c;
  const auto r = predict_profiles(in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_TRUE(physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P).empty());
}
