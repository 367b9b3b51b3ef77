// Optimised weights kept where the F1b closure is invertible
// (closure_weights.hpp), on the two-seed reduced-scale study's collapse state points
// (tests/analysis/data/small_seeds/*_points.csv). The relations' own optima (spheres mu_p 0.2:
// r = 0.254, s = 1.073; rods: 0.315, 1.149) put F2's slopes below the F1b closure's bound on
// every branch; predict then refused the nearly jammed spheres run (the closure folds) and the
// rods' held-out Kolmogorov run (it cannot carry the flow). The constrained weights cost 10-14 %
// in S and both converge.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "collapse/closure_weights.hpp"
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

using namespace densus::analysis;

namespace {
const std::string dir = DENSUS_SMALL_SEEDS_DATA;

struct Optimised {
  PointSet set;
  double phi_JH = std::nan("");
  System sys = System::spheres;
  std::vector<LawFit> free, constrained;
  std::vector<Relation> rels;
  std::vector<OptimumResult> optima;
  ConstrainedWeights cw;
};

// as `collapse` (without bootstrap): free optima one relation at a time, then the constraint
Optimised optimise(const std::string& name, System sys) {
  Optimised o;
  o.sys = sys;
  o.set = load_points({dir + "/" + name + "_points.csv"}, PhiEstimator::overlap);
  o.phi_JH = fit_homogeneous_laws(o.set.homogeneous(), true)[1].value[0];
  auto spec = paper_spec(sys);
  o.rels = relations(spec);
  for (const auto& rel : o.rels) {
    o.optima.push_back(optimise_relation(rel, o.set.points, 0));
    const auto& x = o.optima.back();
    if (x.relation == "F2") {
      spec.f2_p = x.optimum;
      spec.f2_q = 2 - x.optimum;
    }
    if (x.relation == "F3") spec.f3_r = x.optimum;
    if (x.relation == "F1b") spec.f1b_s = x.optimum;
  }
  o.free = fit_master_curves(o.set.points, spec, o.phi_JH);
  o.cw = constrain_closure_weights(o.rels, o.set.points, o.optima, o.free);
  spec.f3_r = o.cw.constrained.r;
  spec.f1b_s = o.cw.constrained.s;
  o.constrained = fit_master_curves(o.set.points, spec, o.phi_JH);
  return o;
}

double min_of(const std::vector<double>& v) {
  double m = INFINITY;
  for (const double x : v) m = std::min(m, x);
  return m;
}

// predict from the default (uniform) start with the calibrated auto closure; residual, or
// infinity where predict refuses
double residual(const Optimised& o, const std::vector<LawFit>& laws, const std::string& file,
                PredictResult* out = nullptr, Closure* closure = nullptr) {
  const auto run = test::measured_run(dir + "/" + file);
  const auto cal =
      calibrate_closure(laws, o.set.points, o.sys, ClosureMode::automatic, o.phi_JH, 0.005);
  Closure cl(cal.laws, o.sys, ClosureMode::automatic, o.phi_JH);
  cl.set_largest_root(cal.largest_root);
  cl.restrict_to_data(data_range(o.set.points).phi_lo, run.in.phi_bar);
  try {
    const auto r = predict_profiles(run.in, cl);
    if (out) *out = r;
    if (closure) *closure = cl;
    return r.residual;
  } catch (const InputError&) {
    return INFINITY;
  }
}
}  // namespace

TEST(ClosureWeights, SlopeMinIsWhereTheJammingExponentReachesItsBound) {
  // beta = (p - r q) e / det_k: at the bound slope det = (p - r q) e / kMaxJammingExponent
  const ClosureWeights w{1.49, 0.51, 0.25, 1.07, 2.0};
  const double a = f1b_slope_min(w);
  EXPECT_NEAR(f1b_determinant(w, a), (w.p - w.r * w.q) * w.e / kMaxJammingExponent, 1e-12);
  // paper weights (s = 1): det = r (alpha - q)
  const ClosureWeights paper{1.4, 0.6, 1.1, 1.0, 2.0};
  EXPECT_NEAR(f1b_determinant(paper, 0.617), 1.1 * (0.617 - 0.6), 1e-12);
  EXPECT_TRUE(std::isnan(f1b_slope_min({1.4, 0.6, 3.0, 1.0, 2.0})));  // r q >= p
}

TEST(ClosureWeights, SpheresFreeOptimumFoldsAndTheConstrainedOneDoesNot) {
  const auto o = optimise("spheres_mup0.2", System::spheres);
  ASSERT_TRUE(o.cw.checked);
  EXPECT_NEAR(o.cw.free.r, 0.2536, 2e-3);  // collapse.txt of the study
  EXPECT_NEAR(o.cw.free.s, 1.0731, 2e-3);
  EXPECT_LT(min_of(f1b_invertibility_margins(o.free)), -0.4);
  EXPECT_TRUE(o.cw.moved);
  ASSERT_TRUE(o.cw.feasible);
  EXPECT_GE(min_of(o.cw.margin), 0.0);
  // the refitted laws (F2 unchanged) meet the condition the calibration needs
  EXPECT_GE(min_of(f1b_invertibility_margins(o.constrained)), 0.0);
  // what it costs: within the S+1 intervals, S up 10 % (F3) and 14 % (F1b)
  EXPECT_FALSE(o.cw.outside_S1);
  EXPECT_NEAR(o.cw.S_F3 / o.cw.S_F3_min, 1.10, 0.03);
  EXPECT_NEAR(o.cw.S_F1b / o.cw.S_F1b_min, 1.14, 0.03);
  // the paper's weights meet it already (their predictions converge)
  auto paper = fit_master_curves(o.set.points, paper_spec(System::spheres), o.phi_JH);
  EXPECT_GT(min_of(f1b_invertibility_margins(paper)), 0.2);
}

TEST(ClosureWeights, NearlyJammedSpheresRunConvergesWithTheConstrainedWeights) {
  // in-sample phi_bar 0.60: with the free optimum the F1b closure folds (J has a minimum above
  // phi_bar) and the balance has no solution (study: max residual 0.22)
  const auto o = optimise("spheres_mup0.2", System::spheres);
  EXPECT_GT(residual(o, o.free, "IH_phi0.600.h5"), 1e-6);
  PredictResult r;
  Closure cl(o.constrained, o.sys, ClosureMode::automatic, o.phi_JH);
  ASSERT_LT(residual(o, o.constrained, "IH_phi0.600.h5", &r, &cl), 1e-9);
  const auto run = test::measured_run(dir + "/IH_phi0.600.h5");
  const auto v = physical_violations(r, data_range(o.set.points), cl.phi_max(), run.P);
  EXPECT_TRUE(v.empty()) << v.front();
}

TEST(ClosureWeights, RodsHeldOutKolmogorovRunConvergesWithTheConstrainedWeights) {
  // the free optimum (r 0.315, s 1.149): "the closure cannot carry the flow" (max residual
  // 0.061); constrained (r 0.447, s 1.080, S up 7 % and 3 %): P +3 %, J 15 %
  const auto o = optimise("rods_ar1.5", System::rods);
  EXPECT_TRUE(o.cw.moved && o.cw.feasible);
  EXPECT_NEAR(o.cw.constrained.r, 0.447, 0.01);
  EXPECT_NEAR(o.cw.constrained.s, 1.080, 0.01);
  EXPECT_GT(residual(o, o.free, "rods_KOL_phi0.580_k0.048.h5"), 1e-6);
  PredictResult r;
  ASSERT_LT(residual(o, o.constrained, "rods_KOL_phi0.580_k0.048.h5", &r), 1e-9);
  const auto run = test::measured_run(dir + "/rods_KOL_phi0.580_k0.048.h5");
  EXPECT_NEAR(r.P / run.P, 1.0, 0.1);
}

TEST(ClosureWeights, NoInvertibleWeightsInTheRangeIsSaid) {
  // F2 slopes far below q and F1b's weight searched only over [1, 2]: for s >= 1 the condition
  // needs r (s alpha_k - q) >= p (s - 1) + ..., with alpha_k < 0 no r > 0 meets it
  auto o = optimise("spheres_mup0.2", System::spheres);
  for (auto& r : o.rels)
    if (r.name == "F1b") r.lo = 1.0;
  for (auto& l : o.free)
    if (l.name == "F2")
      for (std::size_t i = 1; i < l.value.size(); ++i) l.value[i] = -1;
  const auto cw = constrain_closure_weights(o.rels, o.set.points, o.optima, o.free);
  EXPECT_TRUE(cw.moved);
  EXPECT_FALSE(cw.feasible);
  EXPECT_NE(cw.note.find("keep the F1b closure invertible"), std::string::npos) << cw.note;
  EXPECT_NE(cw.note.find("uses the free optimum"), std::string::npos) << cw.note;
}
