// Predictions on the larger reduced-scale study (results/small of workflow/config/small.yaml:
// spheres 10 x 40 x 10, rods 8 x 32 x 8, bins of width a): the collapse's state points
// (tests/analysis/data/small/*_points.csv, as `collapse` reads them from the profiles, overlap
// phi) and the measured profiles of the runs whose prediction failed before. Each test pins
// one diagnosed cause:
//   (a) the held-out two-harmonic run (spheres mu_p 0.2, phi_bar 0.575), and a plain sinusoid
//       at that phi_bar: F3's jamming point ran onto the densest bin in the collapse (error 0,
//       taken as placed) and ended the closure's phi range there; Powell's method on the local
//       balance stopped with a singular Jacobian;
//   (c) rods at phi_bar 0.61 with optimised weights: F3's calibrated jamming point fell below
//       F1b's, so mu diverged at the end of the range while J was still finite;
//   (b) spheres mu_p 0.2 at phi_bar 0.60 with optimised weights, and the two-harmonic run with
//       them: the F1b closure folds (F2's slopes straddle its coefficient), its J has a minimum
//       1.0e-4 at phi 0.68 and no state gives the stagnation bins less: refused, saying so.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <random>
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
const std::string dir = DENSUS_SMALL_DATA;
using test::calibrated;
using test::law;
using test::Relations;

// as `collapse`: phi_J^H from the homogeneous points, master curves with the paper's weights or
// the optimised ones `collapse` found on these points
Relations relations_of(const std::string& name, System sys, bool optimum = false) {
  auto spec = paper_spec(sys);
  if (optimum && sys == System::spheres) {
    spec.f2_p = 1.37201171875;   // as `collapse` found them (to the last digit: the calibration
    spec.f3_r = 0.235029296875;  // that follows is sensitive to changes of 1e-10 in them)
    spec.f1b_s = 1.0421484375;
  } else if (optimum) {
    spec.f2_p = 1.49390625;
    spec.f3_r = 0.3314013671875;
    spec.f1b_s = 1.10291015625;
  }
  spec.f2_q = 2 - spec.f2_p;
  return test::relations_from(dir + "/" + name + "_points.csv", sys, spec);
}

using Run = test::MeasuredRun;

// the measured run; sinusoidal U of its kappa, or the two-harmonic flow
// U = 0.044 sin(2 pi y/Ly) + 0.008 sin(4 pi y/Ly) of the held-out run
Run run_of(const std::string& file, bool two_harmonic = false) {
  return two_harmonic ? test::measured_run(dir + "/" + file, 0.044, 0.008)
                      : test::measured_run(dir + "/" + file);
}

double densest_ih(const Relations& rel) {
  double m = 0;
  for (const auto& p : rel.set.points)
    if (!p.homogeneous) m = std::max(m, p.phi);
  return m;
}
}  // namespace

TEST(PredictSmall, JammingPointOnTheDensestBinIsNotDetermined) {
  // F3 with the paper's weights is flat up to its jamming point (ln D1 ~ 50): the fit ran phi_J
  // onto the densest bin (0.688667), where GSL's covariance gives an error of exactly 0. That
  // was read as "placed" (and, in collapse, as fixed by the user): the closure's phi range then
  // ended on that bin. It is reported as not determined now
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto& f3 = law(rel.laws, "F3");
  EXPECT_NEAR(f3.value[2], densest_ih(rel), 1e-6);
  EXPECT_TRUE(std::isnan(f3.error[2]));
  EXPECT_FALSE(jamming_point_fixed(f3));
  bool flagged = false;
  for (const auto& w : unconstrained_parameters(f3, rel.set.points, rel.phi_JH))
    flagged = flagged || w.find("phi_J^IH") != std::string::npos;
  EXPECT_TRUE(flagged);
  // a collapse file written before (error 0, no note) is flagged as well
  auto old = f3;
  old.error[2] = 0;
  flagged = false;
  for (const auto& w : unconstrained_parameters(old, rel.set.points, rel.phi_JH))
    flagged = flagged || w.find("lies on the densest data point") != std::string::npos;
  EXPECT_TRUE(flagged);
}

TEST(PredictSmall, HeldOutTwoHarmonicConverges) {
  // (a) paper weights: the closure's range now extends past the densest bin to F1b's jamming
  // point, with F3's at or above it, and the balance converges (the auto blend does not: its
  // J(phi) dips at the hand-over, and `predict` falls back to F1b alone, as here)
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto run = run_of("TH_phi0.575_k0.044_0.008.h5", true);
  CalibrationResult cal;
  const auto cl = calibrated(rel, ClosureMode::f1b, run.in.phi_bar, &cal);
  EXPECT_NE(cal.message.find("kept at or above F1b's"), std::string::npos) << cal.message;
  EXPECT_GE(law(cal.laws, "F3").value[2], law(cal.laws, "F1b").value[2]);
  EXPECT_GT(cl.phi_max(), densest_ih(rel) + 0.02);  // was the densest bin itself
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  const auto v = physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P);
  EXPECT_TRUE(v.empty()) << v.front();
  EXPECT_NEAR(r.P / run.P, 1.0, 0.45);  // measured: 30 % high
  // denser next to the stagnation planes (y = 8.07, 31.93) than in the fastest shear
  EXPECT_GT(r.phi[8] + r.phi[31], r.phi[0] + r.phi[20] + 0.1);
}

TEST(PredictSmall, SinusoidAtTheTwoHarmonicPhiBarConverges) {
  // (a) a plain sinusoid at phi_bar 0.575 (kappa 0.044, Ly 40, 40 bins) failed too, in the local
  // balance already: Powell's method drove the stagnation bins onto the edge of the phi range and
  // stopped with a singular Jacobian. The local balance is solved exactly now, then continued
  const auto rel = relations_of("spheres_mup0.2", System::spheres, true);
  auto run = run_of("TH_phi0.575_k0.044_0.008.h5");
  const double k = 2 * std::numbers::pi / run.in.ly, dy = run.in.ly / 40.0;
  for (std::size_t l = 0; l < 40; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * dy;
    run.in.U[l] = 0.044 * std::sin(k * y);
    run.in.U_face[l] = 0.044 * std::sin(k * (y + 0.5 * dy));
    run.in.sign[l] = std::cos(k * y) > 0 ? 1.0 : -1.0;
  }
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_TRUE(physical_violations(r, data_range(rel.set.points), cl.phi_max(), 0).empty());
}

TEST(PredictSmall, RodsOptimisedWeightsConvergeWithF3JammingAboveF1b) {
  // (c) rods at phi_bar 0.61, optimised weights: F3's jamming point, calibrated on its own, fell
  // just below F1b's (0.7232 against 0.7236), so mu^r = F1b/F3 diverged at the end of the range
  // with J finite and the continuation stalled (max |residual| 0.048). Kept at or above F1b's,
  // mu -> 0 where J -> 0
  const auto rel = relations_of("rods_ar1.5", System::rods, true);
  const auto run = run_of("rods_IH_phi0.610.h5");
  CalibrationResult cal;
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar, &cal);
  EXPECT_GE(law(cal.laws, "F3").value[2], law(cal.laws, "F1b").value[2]);
  double J, mu, th;
  ASSERT_TRUE(cl.eval(cl.phi_max() - 1e-4, J, mu, th));
  EXPECT_LT(mu, 0.5);  // no divergence at the end of the range
  const auto r = predict_profiles(run.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  const auto v = physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P);
  EXPECT_TRUE(v.empty()) << v.front();
  // measured: 5 % low with the collapse's own fits, 37 % high with these; the master curves
  // refitted from this CSV differ from those by ~1e-5 (an unconstrained F3 phi_J^IH at 1.09),
  // enough for the calibration to end in another local optimum
  EXPECT_NEAR(r.P / run.P, 1.0, 0.45);
}

TEST(PredictSmall, FoldedClosureIsRefusedWithTheReason) {
  // (b) spheres mu_p 0.2, optimised weights, phi_bar 0.60 (and the two-harmonic run): F2's
  // slopes alpha_1 = 1.07 and alpha_2 = 0.70 straddle the F1b closure's coefficient 0.84, so its
  // smallest root has a minimum (J = 1.0e-4 at phi 0.68), rises beyond it and vanishes at the
  // J_hi break near 0.70; the stagnation bins need a smaller J (measured 1e-5 to 2e-4). No state
  // solves the balance: `predict` refuses, naming the minimum and the fold. Since the
  // calibration keeps the closure's J falling above the data (docs/predict.md §8), phi_bar 0.60
  // converges; the two-harmonic run is still refused, now at the stagnation planes' stress jump
  const auto rel = relations_of("spheres_mup0.2", System::spheres, true);
  {
    const auto run = run_of("IH_phi0.600.h5");
    const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
    const auto r = predict_profiles(run.in, cl);
    EXPECT_LT(r.residual, 1e-9);
    const auto v = physical_violations(r, data_range(rel.set.points), cl.phi_max(), run.P);
    EXPECT_TRUE(v.empty()) << v.front();
  }
  const auto run = run_of("TH_phi0.575_k0.044_0.008.h5", true);
  const auto cl = calibrated(rel, ClosureMode::automatic, run.in.phi_bar);
  try {
    predict_profiles(run.in, cl);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    const std::string m = e.what();
    // the stagnation bins at the jamming end with J ~ 1e-33: the stress jump is what fails
    EXPECT_NE(m.find("J and mu vanish there already"), std::string::npos) << m;
    EXPECT_NE(m.find("folds at the F2 break J_hi"), std::string::npos) << m;
  }
}

TEST(PredictSmall, BandsCoverTheNominalFractionOfSyntheticData) {
  // Synthetic IH data with known scatter: the calibrated closure of these points taken as the
  // truth, each IH point's J, mu, Theta_s multiplied by exp(run offset + bin noise), the offsets
  // N(0, 0.3^2) per run (24 runs of the real runs' phi) and the noise N(0, 0.3^2) per bin. The
  // closure calibrated on them estimates the two scatters; held-out synthetic runs (the truth
  // shifted by a new run offset, solved for a sinusoid, plus bin noise; phi off by the J noise
  // over |dlnJ/dphi|) fall inside the 68 % bands in about 68 % of the bins
  const auto rel = relations_of("spheres_mup0.2", System::spheres);
  const auto truth_cal =
      calibrate_closure(rel.laws, rel.set.points, rel.sys, ClosureMode::f1b, rel.phi_JH, 0.005);
  Closure truth(truth_cal.laws, rel.sys, ClosureMode::f1b, rel.phi_JH);
  truth.set_largest_root(truth_cal.largest_root);
  const double sb = 0.3, sw = 0.3;
  std::mt19937 gen(7);
  std::normal_distribution<double> nd;
  std::vector<Point> synth;
  for (const auto& p : rel.set.points)
    if (p.homogeneous) synth.push_back(p);
  for (int copy = 0; copy < 6; ++copy) {
    std::map<int, std::array<double, 3>> off;
    for (const auto& p : rel.set.points) {
      if (p.homogeneous) continue;
      if (!off.count(p.set)) off[p.set] = {sb * nd(gen), sb * nd(gen), sb * nd(gen)};
      double J, mu, th;
      if (!truth.eval(p.phi, J, mu, th)) continue;
      Point q = p;
      q.set = p.set + 100 * (copy + 1);
      q.J = J * std::exp(off[p.set][0] + sw * nd(gen));
      q.mu = mu * std::exp(off[p.set][1] + sw * nd(gen));
      q.theta = th * std::exp(off[p.set][2] + sw * nd(gen));
      synth.push_back(q);
    }
  }
  const auto cal =
      calibrate_closure(truth_cal.laws, synth, rel.sys, ClosureMode::f1b, rel.phi_JH, 0.005);
  Closure cl(cal.laws, rel.sys, ClosureMode::f1b, rel.phi_JH);
  cl.set_largest_root(cal.largest_root);
  cl.restrict_to_data(data_range(synth).phi_lo, 0.55);
  const auto sc = closure_scatter(cl, synth);
  EXPECT_EQ(sc.n_sets, 24u);
  for (int q = 0; q < 3; ++q) {
    EXPECT_NEAR(sc.within[q], sw, 0.1) << q;
    EXPECT_NEAR(sc.between[q], sb, 0.15) << q;
  }
  // held-out runs: sinusoid kappa 0.044 in Ly 40 (40 bins), phi_bar 0.55
  auto run = run_of("TH_phi0.575_k0.044_0.008.h5");
  run.in.phi_bar = 0.55;
  for (std::size_t l = 0; l < 40; ++l) {
    const double k = 2 * std::numbers::pi / 40, y = static_cast<double>(l) + 0.5;
    run.in.U[l] = 0.044 * std::sin(k * y);
    run.in.U_face[l] = 0.044 * std::sin(k * (y + 0.5));
    run.in.sign[l] = std::cos(k * y) > 0 ? 1.0 : -1.0;
  }
  const auto central = predict_profiles(run.in, cl);
  const auto b = prediction_bands_cov(cal, synth, rel.sys, ClosureMode::f1b, rel.phi_JH, 0.005,
                                      run.in, central, 60, 4242, &sc);
  ASSERT_TRUE(b.with_scatter);
  ASSERT_GE(b.n_ok, 30u) << b.note;
  std::size_t inside[4] = {0, 0, 0, 0}, n = 0, p_in = 0, runs = 0;
  for (int rep = 0; rep < 40; ++rep) {
    Closure t = truth;
    t.set_offsets(sb * nd(gen), sb * nd(gen), sb * nd(gen));
    t.restrict_to_data(data_range(synth).phi_lo, 0.55);
    PredictResult tr;
    try {
      tr = predict_profiles(run.in, t);
    } catch (const InputError&) {
      continue;
    }
    ++runs;
    p_in += tr.P >= b.P_lo && tr.P <= b.P_hi;
    for (std::size_t l = 0; l < 40; ++l) {
      const double eJ = sw * nd(gen);
      double Ja, Jz, mm, tt;
      const double h = 1e-4;
      t.eval(tr.phi[l] - h, Ja, mm, tt);
      t.eval(tr.phi[l] + h, Jz, mm, tt);
      const double slope = std::abs(std::log(Jz / Ja) / (2 * h));
      const double phi_m = tr.phi[l] + eJ / slope;
      const double J_m = tr.J[l] * std::exp(sw * nd(gen));
      const double mu_m = tr.mu[l] * std::exp(sw * nd(gen));
      const double th_m = tr.theta[l] * std::exp(sw * nd(gen));
      inside[0] += phi_m >= b.phi_lo[l] && phi_m <= b.phi_hi[l];
      inside[1] += J_m >= b.J_lo[l] && J_m <= b.J_hi[l];
      inside[2] += mu_m >= b.mu_lo[l] && mu_m <= b.mu_hi[l];
      inside[3] += th_m >= b.theta_lo[l] && th_m <= b.theta_hi[l];
      ++n;
    }
  }
  ASSERT_GE(runs, 30u);
  const char* names[4] = {"phi", "J", "mu", "Theta_s"};
  for (int q = 0; q < 4; ++q) {
    const double f = static_cast<double>(inside[q]) / static_cast<double>(n);
    EXPECT_NEAR(f, 0.68, 0.1) << names[q];  // measured: 0.71, 0.64, 0.72, 0.69
  }
  // P: 20 of 40 inside. Its band is narrower than nominal: 25 of the 60 draws do not solve
  // (their closure has no J at phi_bar; dropped, not hidden: b.note), and the calibration's
  // covariance treats the bins of a run as independent
  EXPECT_GE(static_cast<double>(p_in) / static_cast<double>(runs), 0.35);
}
