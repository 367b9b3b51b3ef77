// A lone sphere relaxes to the streaming flow with the Stokes time constants (SPEC §3.1).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace densus;

class LoneSphere : public ::testing::TestWithParam<double> {};

TEST_P(LoneSphere, RelaxesToShearFlowVelocityAndSpin) {
  const double a = GetParam(), rate = 0.05, ly = 30;
  Scene s(Box(30, ly, 30), std::make_shared<SimpleShear>(rate, ly));
  const double y0 = 22.0;  // U = rate (y0 - Ly/2) = 0.35
  s.particles.add(Vec3(15, y0, 15), a, 1.0);
  s.forces = {std::make_shared<StokesDrag>()};
  test::integrate(s);
  s.choose_time_step();
  const double m = s.particles.mass[0], I = s.particles.inertia[0];
  const double tau = m / (6 * pi * a), tau_r = I / (8 * pi * a * a * a);
  EXPECT_NEAR(tau, 2.0 * a * a / 9.0, 1e-12);  // rho = eta = 1: tau = 2 a^2 / 9
  EXPECT_NEAR(tau_r, a * a / 15.0, 1e-12);     // tau_r = a^2 / 15
  const double U = rate * (y0 - ly / 2), Omega = -0.5 * rate;
  const double dt = s.dt();
  for (int checkpoint = 1; checkpoint <= 4; ++checkpoint) {
    const auto steps = static_cast<Index>(std::llround(0.5 * tau / dt));
    s.run(steps);
    // The integrator's discrete solution is (1 - dt/tau)^n; compare with exp(-t/tau) to
    // O(dt/tau), and the full-step velocity v(n-1/2) + F dt/2m against the exact one.
    const double t = s.time();
    const double u_full = s.particles.v[0].x() + s.particles.f[0].x() * dt / (2 * m);
    const double expected = U * (1 - std::exp(-t / tau));
    EXPECT_NEAR(u_full, expected, 2 * dt / tau * std::abs(U)) << "t = " << t;
    const double w_full = s.particles.w[0].z() + s.particles.t[0].z() * dt / (2 * I);
    EXPECT_NEAR(w_full, Omega * (1 - std::exp(-t / tau_r)), 2 * dt / tau_r * std::abs(Omega));
  }
  // Long after: the sphere moves with the fluid, y unchanged.
  s.run(static_cast<Index>(20 * tau / dt));
  EXPECT_NEAR(s.particles.v[0].x(), U, 1e-9);
  EXPECT_NEAR(s.particles.w[0].z(), Omega, 1e-9);
  EXPECT_NEAR(s.particles.x[0].y(), y0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(SmallAndLarge, LoneSphere, ::testing::Values(1.0, 1.4));

TEST(LoneSphere, RelaxesInSinusoidalFlow) {
  const double L = 40, kappa = 0.02;
  Scene s(Box(20, L, 20), std::make_shared<Sinusoidal>(kappa, L));
  const double y0 = 7.0;
  s.particles.add(Vec3(5, y0, 5), 1.0, 1.0);
  s.forces = {std::make_shared<StokesDrag>()};
  test::integrate(s);
  s.choose_time_step();
  s.run(static_cast<Index>(30 * (2.0 / 9.0) / s.dt()));
  const double k = 2 * pi / L;
  // u_x follows U(y) as y stays fixed (U has no y component).
  EXPECT_NEAR(s.particles.v[0].x(), kappa * std::sin(k * y0), 1e-9);
  EXPECT_NEAR(s.particles.w[0].z(), -0.5 * kappa * k * std::cos(k * y0), 1e-9);
}
