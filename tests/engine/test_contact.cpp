// Hookean contact kernel (SPEC §3.3) and the contact history kept by the pair loop.
#include <gtest/gtest.h>

#include "forces/hookean_contact.hpp"
#include "helpers.hpp"

using namespace densus;

namespace {
PairGeometry pair(double ai, double aj, double h, const Vec3& dv) {
  const double r = ai + aj + h;
  return make_pair_geometry(Vec3(0, r, 0), r, dv, ai, aj, Vec3::Zero(), Vec3::Zero());
}
}  // namespace

TEST(Contact, HookeanNormalForce) {
  ContactParams p;  // k_n = 7000
  Vec3 xi = Vec3::Zero();
  PairForce out;
  ASSERT_TRUE(hookean_contact_force(p, pair(1.0, 1.4, -0.01, Vec3::Zero()), 1e-4, xi, out));
  // n = +y (i to j); overlap 0.01 pushes i to -y with k_n delta = 70.
  EXPECT_NEAR(out.f_i.y(), -70.0, 1e-10);
  EXPECT_NEAR(out.f_i.x(), 0.0, 1e-14);
  PairForce none;
  EXPECT_FALSE(hookean_contact_force(p, pair(1.0, 1.4, 0.001, Vec3::Zero()), 1e-4, xi, none));
  EXPECT_EQ(none.f_i.norm(), 0.0);
}

TEST(Contact, TangentialSpringAccumulatesThenSlidesAtCoulombCap) {
  ContactParams p;
  p.mu_p = 0.2;
  const double dt = 1e-4, delta = 0.01, vt = 0.5;
  Vec3 xi = Vec3::Zero();
  const double cap = p.mu_p * p.k_n * delta;  // 14
  // k_t |xi| = 7000 * n * vt * dt reaches the cap after 14 / (7000 * 5e-5) = 40 steps.
  for (int step = 1; step <= 60; ++step) {
    PairForce out;
    hookean_contact_force(p, pair(1, 1, -delta, Vec3(vt, 0, 0)), dt, xi, out);
    const double expected = std::min(p.k_t * step * vt * dt, cap);
    EXPECT_NEAR(out.f_i.x(), expected, 1e-9) << "step " << step;
    // Torque on both spheres a n x F: n = y^, F = +x -> -z, same sign on i and j.
    EXPECT_NEAR(out.torque_i.z(), -1.0 * out.f_i.x(), 1e-12);
    EXPECT_NEAR(out.torque_j.z(), -1.0 * out.f_i.x(), 1e-12);
  }
  EXPECT_NEAR(p.k_t * xi.norm(), cap, 1e-9);
  // Reversing the sliding unloads the spring elastically (no sliding until the cap again).
  PairForce back;
  hookean_contact_force(p, pair(1, 1, -delta, Vec3(-vt, 0, 0)), dt, xi, back);
  EXPECT_NEAR(back.f_i.x(), cap - p.k_t * vt * dt, 1e-9);
}

TEST(Contact, SpringRotatesIntoTangentPlaneKeepingLength) {
  ContactParams p;
  p.mu_p = 10;                // no cap
  Vec3 xi(0.001, 0.0005, 0);  // has a component along the new normal (+y)
  PairForce out;
  hookean_contact_force(p, pair(1, 1, -0.01, Vec3::Zero()), 1e-4, xi, out);
  EXPECT_NEAR(xi.y(), 0, 1e-15);
  EXPECT_NEAR(xi.norm(), std::sqrt(0.001 * 0.001 + 0.0005 * 0.0005), 1e-15);
}

TEST(Contact, FrictionlessHasNoTangentialForce) {
  ContactParams p;  // mu_p = 0
  Vec3 xi = Vec3::Zero();
  PairForce out;
  hookean_contact_force(p, pair(1, 1, -0.01, Vec3(1, 0, 1)), 1e-4, xi, out);
  EXPECT_EQ(out.f_i.x(), 0);
  EXPECT_EQ(out.f_i.z(), 0);
  EXPECT_EQ(xi.norm(), 0);
}

TEST(Contact, PairLoopKeepsHistoryAndDropsItOnSeparation) {
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.particles.add(Vec3(10, 11.99, 10), 1.0, 1.0);  // overlap 0.01
  s.particles.v[1] = Vec3(0.5, 0, 0);              // j slides along x
  ContactParams con;
  con.mu_p = 0.2;
  auto pairs = std::make_shared<PairForces>(std::nullopt, con, 0.3);
  s.forces = {pairs};  // no integrator: geometry frozen, spring keeps loading
  s.set_dt(1e-4);
  s.run(10);
  ASSERT_EQ(pairs->neighbours().pair_count(), 1u);
  EXPECT_NEAR(pairs->neighbours().pair_state()[0].x(), 10 * 0.5 * 1e-4, 1e-15);
  EXPECT_NEAR(s.particles.f[0].x(), 7000 * 10 * 0.5 * 1e-4, 1e-9);
  EXPECT_NEAR(s.particles.f[1].x(), -7000 * 10 * 0.5 * 1e-4, 1e-9);
  // Separate the pair (still within the neighbour list): the spring is forgotten.
  s.particles.x[1].y() = 12.05;
  s.run(1);
  EXPECT_EQ(pairs->neighbours().pair_state()[0].norm(), 0.0);
  // Touch again: loading restarts from zero.
  s.particles.x[1].y() = 11.99;
  s.run(1);
  EXPECT_NEAR(pairs->neighbours().pair_state()[0].x(), 0.5 * 1e-4, 1e-15);
}
