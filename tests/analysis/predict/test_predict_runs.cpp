// Collapse and predict on real runs: a committed set of profiles (homogeneous shear at phi 0.45, 0.52,
// 0.56, 0.58 and a Kolmogorov run at phi_bar 0.55, 300 particles, tests/analysis/data/issue11) on
// which collapse and predict used to fail. Each test pins one diagnosed cause:
//   centre-binned phi layers in bins of 2a (and dragged phi_J onto an outlier),
//   the F2 branch below J_lo had no data but a free slope,
//   the smallest root of the F1b closure lies a decade below every data point,
//   the F1a closure's J(phi) has a maximum below the J the flow needs (refused, with reason),
//   the bootstrap gave nothing with two data sets.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "core/error.hpp"
#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"
#include "profiles/profile_io.hpp"
#include "profiles/profiles.hpp"

using namespace densus::analysis;

namespace {
const std::string dir = DENSUS_ISSUE11_DATA;
// all five runs, or without h0.56 (on which the F1b closure with the paper's weights solves)
std::vector<std::string> files(bool with_056 = true) {
  std::vector<std::string> f = {dir + "/h0.45_prof.h5", dir + "/h0.52_prof.h5",
                                dir + "/h0.58_prof.h5", dir + "/k055_prof.h5"};
  if (with_056) f.push_back(dir + "/h0.56_prof.h5");
  return f;
}

struct Setup {
  PointSet set;
  double phi_JH = std::nan("");
  std::vector<LawFit> laws;
  PredictInput in;
  double P_meas = 0;
};

Setup setup(PhiEstimator est = PhiEstimator::overlap, bool with_056 = true) {
  Setup s;
  s.set = load_points(files(with_056), est);
  const auto hom = s.set.homogeneous();
  // as `collapse`: phi_J^H from the H points when there are at least 4
  if (hom.size() >= 4) s.phi_JH = fit_homogeneous_laws(hom, true)[1].value[0];
  s.laws = fit_master_curves(s.set.points, paper_spec(System::spheres), s.phi_JH);
  ProfileResult m;
  ProfileRunInfo info;
  read_profiles_h5(dir + "/k055_prof.h5", m, info);
  const std::size_t nb = m.geometry.nbins;
  s.in.ly = m.geometry.ly;
  s.in.phi_bar = m.box.phi;
  s.P_meas = m.box.P;
  const double k2 = 2 * std::numbers::pi / s.in.ly;
  for (std::size_t l = 0; l < nb; ++l) {
    const double y = (static_cast<double>(l) + 0.5) * s.in.ly / static_cast<double>(nb);
    s.in.U.push_back(info.kappa * std::sin(k2 * y));
    s.in.U_face.push_back(info.kappa *
                          std::sin(k2 * (y + 0.5 * s.in.ly / static_cast<double>(nb))));
    s.in.sign.push_back(std::cos(k2 * y) > 0 ? 1.0 : -1.0);
  }
  return s;
}

Closure closure(const Setup& s, ClosureMode mode) {
  Closure cl(s.laws, System::spheres, mode, s.phi_JH);
  choose_root_rule(cl, s.set.points);
  cl.restrict_to_data(data_range(s.set.points).phi_lo, s.in.phi_bar);
  return cl;
}
}  // namespace

TEST(PredictRuns, CentreBinnedPhiLayersInNarrowBins) {
  // bins of 2a hold one or two layers of centres: the centre estimator swings by +-0.1 from
  // bin to bin (densest bin 0.67, above any jamming point), the overlap estimator does not
  double cmax = 0, omax = 0;
  for (const auto& p : load_points(files(), PhiEstimator::centre).inhomogeneous())
    cmax = std::max(cmax, p.phi);
  for (const auto& p : load_points(files(), PhiEstimator::overlap).inhomogeneous())
    omax = std::max(omax, p.phi);
  EXPECT_GT(cmax, 0.65);
  EXPECT_LT(omax, 0.62);
}

TEST(PredictRuns, JammingPointNotParkedOnTheDensestPoint) {
  // the effective variance used to let phi_J sit on the densest point (its residual vanished
  // as 1/f'), with the centre estimator exactly at phi = 0.6722; capped, the fit keeps its
  // distance
  const auto s = setup(PhiEstimator::centre);
  double xmax = 0;
  for (const auto& p : s.set.points) xmax = std::max(xmax, p.phi);
  for (const auto& l : s.laws)
    if (l.name == "F3" || l.name == "F1b") {
      EXPECT_GT(l.value[2] - xmax, 1e-3) << l.name;
    }
}

TEST(PredictRuns, F2BranchWithoutDataIsTiedNotFree) {
  const auto s = setup();
  for (const auto& l : s.laws)
    if (l.name == "F2") {
      EXPECT_EQ(l.value[3], l.value[2]);  // no point below J_lo = 5e-4
      EXPECT_NE(l.message.find("alpha_3 tied to alpha_2 (0 points below J_lo)"), std::string::npos)
          << l.message;
    }
}

TEST(PredictRuns, CollapseFlagsWhatTheDataDoNotConstrain) {
  const auto s = setup();
  std::vector<std::string> all;
  for (const auto& l : s.laws)
    for (const auto& w : unconstrained_parameters(l, s.set.points, s.phi_JH)) all.push_back(w);
  ASSERT_FALSE(all.empty());
  bool a1 = false;
  for (const auto& w : all) a1 = a1 || w.find("F1b: ln_A1") != std::string::npos;
  EXPECT_TRUE(a1);
}

TEST(PredictRuns, BootstrapWorksWithTwoDataSets) {
  const auto s = setup();
  const auto rel = relations(paper_spec(System::spheres))[0];  // F2
  const auto o = optimise_relation(rel, s.set.points, 8);
  EXPECT_EQ(o.n_boot, 8u);
  EXPECT_GT(o.bootstrap_sd, 0.0);
  EXPECT_NE(o.bootstrap_method.find("within each of the 2 data sets"), std::string::npos)
      << o.bootstrap_method;
}

TEST(PredictRuns, F1bClosureTakesTheRootTheDataLieOn) {
  const auto s = setup();
  Closure cl(s.laws, System::spheres, ClosureMode::f1b, s.phi_JH);
  cl.set_largest_root(false);
  const double small = closure_lnJ_rms(cl, s.set.points);
  cl.set_largest_root(true);
  const double large = closure_lnJ_rms(cl, s.set.points);
  EXPECT_GT(small, 2.0);  // a decade and more below the data
  EXPECT_LT(large, 1.0);
  choose_root_rule(cl, s.set.points);
  EXPECT_TRUE(cl.largest_root());
}

TEST(PredictRuns, F1bPaperWeightsConvergeToThePhysicalState) {
  const auto s = setup(PhiEstimator::overlap, false);
  const auto cl = closure(s, ClosureMode::f1b);
  const auto r = predict_profiles(s.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  EXPECT_NEAR(r.P / s.P_meas, 1.0, 0.2);  // the issue: P was 16.6 against 0.091
  EXPECT_TRUE(physical_violations(r, data_range(s.set.points), cl.phi_max(), s.P_meas).empty());
  // denser at the stagnation planes (y = 10, 30) than where the shear is largest (y = 0, 20)
  EXPECT_GT(r.phi[4] + r.phi[5], r.phi[0] + r.phi[19] + 0.02);
}

TEST(PredictRuns, LorentzianStartReachesTheSameSolution) {
  const auto s = setup(PhiEstimator::overlap, false);
  const auto cl = closure(s, ClosureMode::f1b);
  const auto r = predict_profiles(s.in, cl);
  const auto lz = lorentzian_fit(s.in, cl);
  EXPECT_LT(lz.residual, 0.1);  // the bump family alone gets close, not exact
  auto in = s.in;
  in.phi_start = lz.phi;
  in.P_start = lz.P;
  in.c_start = lz.c;
  const auto r2 = predict_profiles(in, cl);
  EXPECT_NEAR(r2.P, r.P, 1e-6 * r.P);
}

TEST(PredictRuns, F1aPaperWeightsRefusedWithTheReason) {
  // F1a_IH fitted on IH bins only gives J(phi) a maximum of ~0.05 at phi ~0.52, short of the
  // ~0.07 the fastest bins carry: mass conservation cannot hold, and predict says so
  const auto s = setup();
  const auto cl = closure(s, ClosureMode::f1a);
  try {
    predict_profiles(s.in, cl);
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the closure cannot carry the flow"), std::string::npos)
        << e.what();
  }
}

TEST(PredictRuns, BandsBracketTheCentralPrediction) {
  const auto s = setup(PhiEstimator::overlap, false);
  const auto cl = closure(s, ClosureMode::f1b);
  const auto r = predict_profiles(s.in, cl);
  const auto b = prediction_bands(s.set.points, s.laws, System::spheres, ClosureMode::f1b, s.phi_JH,
                                  0.005, s.in, r, 8);
  // on this small set most replicas' closures fail (their F2 fold or F1a maximum moves into
  // the way): the failures are counted in the note, not hidden
  EXPECT_EQ(b.n_requested, 8u);
  ASSERT_GE(b.n_ok, 2u) << b.note;
  if (b.n_ok < b.n_requested) {
    EXPECT_NE(b.note.find("to solve"), std::string::npos);
  }
  EXPECT_LT(b.P_lo, b.P_hi);
  EXPECT_LE(b.P_lo, r.P * 1.05);
  EXPECT_GE(b.P_hi, r.P * 0.95);
}

TEST(PredictRuns, F1bClosureFoldAtABreakIsNamed) {
  // with h0.56 added, F2's fitted slopes straddle q (alpha_1 ~ 1.1 > 0.6 > alpha_2 ~ 0.07): the
  // F1b closure's two roots merge at J_hi = 0.01 and its J cannot go lower on that branch; the
  // closure names the fold. The solver's range no longer stops where J(phi) first stops
  // falling (which cut it at the fold, below the phi the stagnation planes need): the balance
  // now solves, and the solution is then judged by the data it was built from
  const auto s = setup();
  const auto cl = closure(s, ClosureMode::f1b);
  EXPECT_NE(cl.fold_note().find("folds at the F2 break J_hi"), std::string::npos) << cl.fold_note();
  const auto r = predict_profiles(s.in, cl);
  EXPECT_LT(r.residual, 1e-9);
  const auto v = physical_violations(r, data_range(s.set.points), cl.phi_max(), s.P_meas);
  EXPECT_TRUE(v.empty()) << v.front();
  EXPECT_NEAR(r.P / s.P_meas, 1.0, 0.2);  // measured: 0.0877 against 0.0934
}
