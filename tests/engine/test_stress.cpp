// Stress sign conventions (SPEC §5): compression gives P > 0, shear gives sigma_xy > 0.
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace densus;

TEST(Stress, CompressedPairHasPositivePressureAndMatchesVirial) {
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.particles.add(Vec3(12.38, 10, 10), 1.4, 1.0);  // overlap 0.02
  auto pairs = std::make_shared<PairForces>(std::nullopt, ContactParams{});
  s.forces = {pairs, std::make_shared<test::StressRequest>()};
  s.set_dt(1e-4);
  s.run(1);
  const Observables o = s.observables();
  const double f = 7000 * 0.02, r = 2.38, V = 8000;
  EXPECT_GT(o.pressure, 0);
  EXPECT_NEAR(o.pressure, f * r / (3 * V), 1e-12);
  EXPECT_NEAR(o.stress(0, 0), -f * r / V, 1e-12);
  EXPECT_NEAR(o.stress(1, 1), 0, 1e-15);
  EXPECT_EQ(s.sums.contacts, 1);
  EXPECT_NEAR(o.contact_number, 1.0, 1e-15);
  // Per-particle stresses split the pair's virial equally and sum to V sigma.
  const Mat3 sum = s.particles.stress_contact[0] + s.particles.stress_contact[1];
  EXPECT_NEAR((sum - V * o.stress_contact).norm(), 0, 1e-10);
  EXPECT_NEAR(s.particles.stress_contact[0](0, 0), -0.5 * f * r, 1e-10);
}

TEST(Stress, AffineShearGivesPositiveShearStress) {
  // Lubrication resists the affine motion of every pair: sigma_xy = (1/V) sum zeta gammadot
  // r^2 n_x^2 n_y^2 > 0 for gammadot > 0, and < 0 when the shear is reversed.
  for (double rate : {0.01, -0.01}) {
    auto sys = test::sheared_packing(200, 0.5, 0.0, rate, 11);
    sys.scene.forces = {sys.pairs};
    sys.scene.set_integrator(nullptr);
    sys.scene.run(1);
    const Observables o = sys.scene.observables();
    EXPECT_GT(o.shear_stress * rate, 0) << "rate " << rate;
  }
}

TEST(Stress, ShearedFrictionalSuspensionHasPositiveShearStressAndPressure) {
  auto sys = test::sheared_packing(300, 0.52, 0.2, 0.02, 5);
  Scene& s = sys.scene;
  s.run(5000);  // let contacts build up
  double sxy = 0, p = 0;
  const int samples = 20;
  for (int k = 0; k < samples; ++k) {
    s.run(250);
    sxy += s.observables().shear_stress / samples;
    p += s.observables().pressure / samples;
  }
  EXPECT_GT(sxy, 0);
  EXPECT_GT(p, 0);
  EXPECT_GT(sxy / p, 0.05);  // mu of a dense suspension is O(0.1-1)
}
