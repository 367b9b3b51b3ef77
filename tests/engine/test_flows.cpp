// Streaming flows: the tabulated profile reproduces the sinusoid; a dilute suspension in
// the sinusoidal flow moves with it (SPEC §3.1).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace densus;

TEST(Flows, TabulatedSinusoidGivesSameForcesAndTorques) {
  const double L = 40, kappa = 0.03;
  std::vector<double> table(256);
  for (std::size_t k = 0; k < table.size(); ++k)
    table[k] = kappa * std::sin(2 * pi * static_cast<double>(k) / 256.0);
  auto run = [&](std::shared_ptr<Flow> flow) {
    auto sys = test::sheared_packing(200, 0.45, 0.2, 0.01, 8);
    Scene s(Box(sys.scene.box.edges().x(), sys.scene.box.edges().y(), sys.scene.box.edges().z()),
            std::move(flow));
    for (Index i = 0; i < sys.scene.particles.size(); ++i) {
      s.particles.add(sys.scene.particles.x[i], sys.scene.particles.radius[i], 1.0);
      s.particles.v[i] = Vec3(0.01 * std::cos(static_cast<double>(i)), 0, 0);
    }
    s.forces = {std::make_shared<PairForces>(LubricationParams{}, ContactParams{}),
                std::make_shared<StokesDrag>()};
    test::integrate(s);
    s.choose_time_step();
    s.run(200);
    return std::pair{s.particles.f, s.particles.t};
  };
  const double ly = test::sheared_packing(200, 0.45, 0.2, 0.01, 8).scene.box.edges().y();
  for (std::size_t k = 0; k < table.size(); ++k)
    table[k] = kappa * std::sin(2 * pi * static_cast<double>(k) / 256.0);
  const auto [fs, ts] = run(std::make_shared<Sinusoidal>(kappa, ly));
  const auto [ft, tt] = run(std::make_shared<TabulatedFlow>(table, ly));
  double fmax = 0, tmax = 0, fdiff = 0, tdiff = 0;
  for (std::size_t i = 0; i < fs.size(); ++i) {
    fmax = std::max(fmax, fs[i].norm());
    tmax = std::max(tmax, ts[i].norm());
    fdiff = std::max(fdiff, (fs[i] - ft[i]).norm());
    tdiff = std::max(tdiff, (ts[i] - tt[i]).norm());
  }
  EXPECT_GT(fmax, 0);
  EXPECT_LT(fdiff, 1e-6 * fmax);  // spline error ~ (dy/L)^4 ~ 1e-10 relative per call
  EXPECT_LT(tdiff, 1e-6 * tmax);
  // Pointwise: value and derivative.
  TabulatedFlow tab(table, L);
  Sinusoidal sin_flow(kappa, L);
  for (double y : {0.0, 3.3, 10.0, 21.7, 39.99, -2.0, 45.0}) {
    EXPECT_NEAR(tab.ux(y), sin_flow.ux(y), 1e-9);
    EXPECT_NEAR(tab.dux_dy(y), sin_flow.dux_dy(y), 1e-8);
  }
  EXPECT_NEAR(tab.max_shear_rate(), sin_flow.max_shear_rate(), 1e-6);
}

TEST(Flows, TabulatedRejectsBadTables) {
  EXPECT_THROW(TabulatedFlow({0.0, 1.0}, 10.0), InputError);
  EXPECT_THROW(TabulatedFlow({0.0, 1.0, NAN, 2.0}, 10.0), InputError);
  EXPECT_THROW(TabulatedFlow({0.0, 1.0, 2.0, 3.0}, -1.0), InputError);
}

TEST(Flows, DiluteSuspensionFollowsSinusoidalFlow) {
  // phi = 0.02: drag dominates, so the mean particle velocity in each slab equals U(y).
  PackingParams pp;
  pp.phi = 0.02;
  pp.seed = 3;
  const Box box(20, 40, 20);
  const Index n = particles_for_phi(box, pp);
  const Packing pk = random_packing(box, n, pp);
  const double kappa = 0.05;
  Scene s(box, std::make_shared<Sinusoidal>(kappa, 40));
  for (std::size_t i = 0; i < pk.x.size(); ++i) s.particles.add(pk.x[i], pk.radius[i], 1.0);
  ContactParams con;
  con.mu_p = 0.2;
  s.forces = {std::make_shared<PairForces>(LubricationParams{}, con),
              std::make_shared<StokesDrag>()};
  test::integrate(s);
  s.choose_time_step();
  s.run(5000);  // ~5 drag times: start-up from rest is over
  const int bins = 8;
  std::vector<double> u(bins, 0), U(bins, 0), count(bins, 0);
  for (int sample = 0; sample < 100; ++sample) {
    s.run(100);
    for (Index i = 0; i < s.particles.size(); ++i) {
      const double y = s.particles.x[i].y();
      const int b = std::min(bins - 1, static_cast<int>(y / 40 * bins));
      u[b] += s.particles.v[i].x();
      U[b] += s.flow().ux(y);
      count[b] += 1;
    }
  }
  for (int b = 0; b < bins; ++b) {
    ASSERT_GT(count[b], 0);
    EXPECT_NEAR(u[b] / count[b], U[b] / count[b], 0.02 * kappa) << "bin " << b;
  }
}
