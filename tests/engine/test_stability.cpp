// The automatic time step is stable; a few times it is not (SPEC §4).
//
// The limit comes from the explicit treatment of the squeeze resistance saturated at h_c:
// for one pair the relative normal velocity obeys v <- v (1 - dt zeta / m_eff), which grows
// without bound once dt > 2 m_eff / zeta. The engine uses dt = 0.45 m_eff / zeta, a factor
// 4.4 below that single-pair limit; in a dense packing, where a sphere feels several such
// pairs at once, the many-body limit is lower (measured: the suspension heats up from about
// 2.5x the automatic step, i.e. 5e-4, as SPEC §4 reports).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace densus;

namespace {
// Largest |u - U| over `steps` (sampled every 500), infinity once non-finite.
double max_peculiar_speed(Scene& s, Index steps) {
  double worst = 0;
  for (Index done = 0; done < steps; done += 500) {
    s.run(500);
    for (Index i = 0; i < s.particles.size(); ++i) {
      const Vec3 rel = s.particles.v[i] - s.flow().velocity(s.particles.x[i]);
      if (!std::isfinite(rel.squaredNorm())) return INFINITY;
      worst = std::max(worst, rel.norm());
    }
  }
  return worst;
}

// Two spheres overlapping deeply (so they stay on the h_c plateau), lubrication only,
// approaching each other at 1e-3: returns |relative normal velocity| after `steps`.
double plateau_pair_speed(double dt_multiple, Index steps) {
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.particles.add(Vec3(11.8, 10, 10), 1.0, 1.0);
  s.particles.v[1].x() = -1e-3;
  LubricationParams lub;
  lub.log_term = false;
  s.forces = {std::make_shared<PairForces>(lub, std::nullopt)};
  test::integrate(s);
  s.choose_time_step();
  s.set_dt(dt_multiple * s.dt());
  s.run(steps);
  return std::abs(s.particles.v[1].x() - s.particles.v[0].x());
}
}  // namespace

TEST(Stability, AutomaticTimeStepIsLubricationLimited) {
  auto sys = test::sheared_packing(100, 0.5, 0.2, 0.01, 1);
  const TimeStepLimits lim = sys.scene.time_step_limits();
  EXPECT_EQ(lim.limiting(), "lubrication");
  EXPECT_NEAR(lim.chosen(), 2.0e-4, 1e-5);  // SPEC §4: 2e-4 converged for these parameters
  EXPECT_NEAR(lim.contact, 1.22e-3, 2e-5);  // SPEC §4: the contact limit alone ~1.2e-3
}

TEST(Stability, PlateauPairDecaysAtAutomaticStepAndGrowsWithoutBoundAtFiveTimesIt) {
  // Factor per step: 1 - 0.45 = 0.55 at the automatic step, 1 - 2.25 = -1.25 at 5x.
  EXPECT_LT(plateau_pair_speed(1.0, 40), 1e-3 * 1e-9);
  const double grown = plateau_pair_speed(5.0, 40);
  EXPECT_GT(grown, 1e-3 * 1e3);
  EXPECT_NEAR(grown, 1e-3 * std::pow(1.25, 40), 0.01 * 1e-3 * std::pow(1.25, 40));
}

TEST(Stability, DenseSuspensionBoundedAtAutomaticStepHotAtFiveTimesIt) {
  // Dense frictional suspension sheared fast so that many pairs sit at the h_c plateau.
  auto stable = test::sheared_packing(300, 0.56, 0.2, 0.05, 2);
  const double dt = stable.scene.dt();
  const double ok = max_peculiar_speed(stable.scene, 8000);
  EXPECT_LT(ok, 0.5) << "at dt = " << dt;  // streaming speeds are ~0.3 here
  EXPECT_GT(stable.scene.sums.contacts, 50);

  auto unstable = test::sheared_packing(300, 0.56, 0.2, 0.05, 2);
  unstable.scene.set_dt(5 * dt);
  const double bad = max_peculiar_speed(unstable.scene, 8000);
  EXPECT_GT(bad, 3 * ok) << "at dt = " << 5 * dt;  // measured ~10x

  // Past the contact limit as well (8x) the run diverges outright.
  auto diverging = test::sheared_packing(300, 0.56, 0.2, 0.05, 2);
  diverging.scene.set_dt(8 * dt);
  EXPECT_FALSE(std::isfinite(max_peculiar_speed(diverging.scene, 2000)));
}

// The splitting integrators (LubricationSplitting) remove the squeeze limit: the plateau pair
// contracts at any dt (test_lubrication_splitting.cpp), the automatic step is the contact one
// (implicit: 0.2 sqrt(m/k_n) = 4.89e-3, 24x the explicit step; Shardlow: 0.05 sqrt(m/k_n)),
// and the dense suspension stays bounded there and far beyond: with the implicit squeeze the
// contacts are overdamped, so nothing blows up even at 64x the explicit contact limit. The
// real limit is accuracy: over the start-up of this suspension P is within 1 % of the
// explicit integrator's from half to twice the automatic step and 6 % low at 8x it
// (measured at 2.45e-3, 9.8e-3, 3.9e-2: 0.8746, 0.8696, 0.818; explicit at 2e-4: 0.8746).
TEST(Stability, SplitSqueezeIsContactLimitedAndBoundedThere) {
  for (const std::string scheme : {"implicit", "shardlow"}) {
    auto stable = test::sheared_packing(300, 0.56, 0.2, 0.05, 2, false, scheme);
    const TimeStepLimits lim = stable.scene.time_step_limits();
    EXPECT_EQ(lim.limiting(), "contact") << scheme;
    EXPECT_NEAR(stable.scene.dt(), scheme == "implicit" ? 4.89e-3 : 1.22e-3, 2e-5) << scheme;
    EXPECT_LT(max_peculiar_speed(stable.scene, 1000), 0.5) << scheme;
    EXPECT_GT(stable.scene.sums.contacts, 50) << scheme;
  }
  auto start_up = [](double multiple, double& peculiar) {
    auto sys = test::sheared_packing(300, 0.56, 0.2, 0.05, 2, false, "implicit");
    sys.scene.set_dt(multiple * sys.scene.dt());
    const auto steps = static_cast<Index>(std::lround(1.6 / sys.scene.dt()));
    peculiar = max_peculiar_speed(sys.scene, 0);
    sys.scene.run(steps);
    for (Index i = 0; i < sys.scene.particles.size(); ++i) {
      const Vec3 rel =
          sys.scene.particles.v[i] - sys.scene.flow().velocity(sys.scene.particles.x[i]);
      peculiar = std::isfinite(rel.norm()) ? std::max(peculiar, rel.norm()) : INFINITY;
    }
    return sys.scene.observables().pressure;
  };
  double u_half = 0, u2 = 0, u8 = 0, u16 = 0;
  const double p_half = start_up(0.5, u_half), p2 = start_up(2, u2), p8 = start_up(8, u8);
  start_up(16, u16);
  EXPECT_NEAR(p2 / p_half, 1.0, 0.01);
  EXPECT_LT(p8 / p_half, 0.97);  // accuracy, not stability, is what ends the range
  for (const double u : {u_half, u2, u8, u16}) EXPECT_LT(u, 0.5);  // bounded even at 16x
}
