// Walls made of wall particles (docs/walls.md) against what is known exactly: the bounded
// flows, a lone sphere relaxing to the streaming flow, frozen and moving walls, Newton's
// third law on the walls, the discrete momentum balance of the suspension, the squeeze
// against a wall particle, and a bitwise resume with moving walls.
#include <gtest/gtest.h>

#include <cmath>

#include "core/tabulated_wall_flow.hpp"
#include "core/walls.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"

using namespace densus;

namespace {

constexpr double kL = 12, kLy = 20, kYb = 2, kYt = 18;

// Wall particles on a square lattice of spacing 2 (touching unit spheres, which the
// neighbour list must never pair): the bottom wall at y = 1, the top one at y = 19.
void add_lattice_walls(Scene& s, double radius = 1.0) {
  for (int ix = 0; ix < 6; ++ix)
    for (int iz = 0; iz < 6; ++iz)
      for (const double y : {1.0, 19.0})
        s.particles.add(Vec3(1 + 2 * ix, y, 1 + 2 * iz), radius, 1.0);
}

std::shared_ptr<Flow> wall_flow(bool couette, double speed) {
  if (couette) return std::make_shared<CouetteFlow>(speed, kYb, kYt);
  return std::make_shared<ChannelFlow>(speed, kYb, kYt);
}

Scene couette_box(double v) {
  return Scene(Box(kL, kLy, kL), std::make_shared<CouetteFlow>(v, kYb, kYt));
}

std::shared_ptr<PairForces> pair_forces(bool contact = true) {
  LubricationParams lub;
  lub.log_term = true;
  ContactParams con;
  con.mu_p = 0.5;
  return std::make_shared<PairForces>(lub, contact ? std::optional(con) : std::nullopt, 0.3);
}

std::shared_ptr<LubricationSplitting> implicit_squeeze(std::shared_ptr<PairForces> pairs) {
  return std::make_shared<LubricationSplitting>(std::move(pairs),
                                                LubricationSplitting::Scheme::Implicit);
}

// Suspension spheres on a loose lattice in the gap, with some slip from the streaming flow.
void add_suspension(Scene& s, int n_side) {
  for (int ix = 0; ix < n_side; ++ix)
    for (int iy = 0; iy < n_side; ++iy)
      for (int iz = 0; iz < n_side; ++iz) {
        const double a = (ix + iy + iz) % 2 ? 1.4 : 1.0;
        const Vec3 x(1 + 2.9 * ix + 0.3 * iy, 3.4 + 2.9 * iy, 1 + 2.9 * iz + 0.2 * ix);
        const Index k = s.particles.add(x, a, 1.0, a > 1 ? 1 : 0);
        s.particles.v[k] = Vec3(s.flow().ux(x.y()) + 0.01 * (iz - 1), 0.002 * (ix - 1), 0);
      }
}

}  // namespace

TEST(WallFlows, CouetteAndChannelProfiles) {
  const CouetteFlow c(0.3, 2, 12);
  EXPECT_DOUBLE_EQ(c.ux(2), -0.3);
  EXPECT_DOUBLE_EQ(c.ux(12), 0.3);
  EXPECT_DOUBLE_EQ(c.ux(7), 0.0);
  EXPECT_DOUBLE_EQ(c.dux_dy(5), 0.06);
  EXPECT_DOUBLE_EQ(c.max_shear_rate(), 0.06);
  // Outside the gap: the nearer wall's velocity, at rest relative to it.
  EXPECT_DOUBLE_EQ(c.ux(0.5), -0.3);
  EXPECT_DOUBLE_EQ(c.ux(13), 0.3);
  EXPECT_DOUBLE_EQ(c.dux_dy(13), 0.0);
  EXPECT_DOUBLE_EQ(c.wall_velocity(1), -0.3);
  EXPECT_DOUBLE_EQ(c.wall_velocity(2), 0.3);
  EXPECT_DOUBLE_EQ(c.lees_edwards_velocity(), 0.0);
  const ChannelFlow p(0.2, 2, 12);
  EXPECT_DOUBLE_EQ(p.ux(7), 0.2);
  EXPECT_DOUBLE_EQ(p.ux(2), 0.0);
  EXPECT_DOUBLE_EQ(p.ux(4.5), 4 * 0.2 * 0.25 * 0.75);
  EXPECT_DOUBLE_EQ(p.dux_dy(2.0 + 1e-12), 4 * 0.2 / 10 * (1 - 2e-13));
  EXPECT_NEAR(p.dux_dy(7), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(p.max_shear_rate(), 0.08);
  EXPECT_DOUBLE_EQ(p.ux(15), 0.0);
  EXPECT_THROW(CouetteFlow(0.1, 5, 5), InputError);
  EXPECT_THROW(ChannelFlow(NAN, 1, 5), InputError);
}

// A natural cubic spline reproduces a linear profile exactly and the Poiseuille parabola to
// the interpolation error of its end conditions; the ends are the walls' velocities.
TEST(WallFlows, TabulatedProfileBetweenWalls) {
  std::vector<double> linear, parabola;
  const std::size_t n = 41;
  for (std::size_t k = 0; k < n; ++k) {
    const double s = static_cast<double>(k) / static_cast<double>(n - 1);
    linear.push_back(0.3 * (2 * s - 1));
    parabola.push_back(4 * 0.2 * s * (1 - s));
  }
  const TabulatedWallFlow lin(linear, 2, 12), par(parabola, 2, 12);
  const CouetteFlow c(0.3, 2, 12);
  const ChannelFlow p(0.2, 2, 12);
  for (const double y : {0.5, 2.0, 2.1, 3.7, 7.0, 11.99, 12.0, 13.0}) {
    EXPECT_NEAR(lin.ux(y), c.ux(y), 1e-14) << y;
    EXPECT_NEAR(lin.dux_dy(y), c.dux_dy(y), 1e-12) << y;
    // (the natural end condition U'' = 0 against the parabola's U'' = -8 U_max / gap^2 costs
    // ~U'' h^2 / 3 next to the walls, h = gap / 40)
    EXPECT_NEAR(par.ux(y), p.ux(y), 1e-4) << y;
  }
  EXPECT_NEAR(par.dux_dy(7.0), 0.0, 1e-6);
  EXPECT_NEAR(par.max_shear_rate(), p.max_shear_rate(), 0.02 * p.max_shear_rate());
  EXPECT_DOUBLE_EQ(lin.wall_velocity(1), -0.3);
  EXPECT_DOUBLE_EQ(lin.wall_velocity(2), 0.3);
  EXPECT_THROW(TabulatedWallFlow({0.0, 1.0}, 2, 12), InputError);
  EXPECT_THROW(TabulatedWallFlow({0.0, NAN, 1.0}, 2, 12), InputError);
}

TEST(Walls, FreezeMarksTheLayerAndRefusesOtherFlows) {
  Scene s = couette_box(0.1);
  add_lattice_walls(s);
  s.particles.add(Vec3(5, 10, 5), 1.0, 1.0);
  const WallCounts n = freeze_walls(s);
  EXPECT_EQ(n.bottom, 36);
  EXPECT_EQ(n.top, 36);
  EXPECT_EQ(s.particles.wall_count(), 72);
  EXPECT_EQ(s.particles.wall.back(), 0);
  EXPECT_DOUBLE_EQ(s.particles.v[0].x(), -0.1);
  EXPECT_DOUBLE_EQ(s.particles.v[1].x(), 0.1);
  EXPECT_EQ(s.particles.inv_mass[0], 0.0);
  Scene periodic = test::still_scene(20);
  periodic.particles.add(Vec3(5, 1, 5), 1.0, 1.0);
  EXPECT_THROW(freeze_walls(periodic), InputError);
  EXPECT_THROW(s.particles.make_wall(0, 3, Vec3::Zero()), InputError);
  EXPECT_THROW(s.particles.make_wall(0, 1, Vec3(0, 0.1, 0)), InputError);
  EXPECT_THROW(s.set_box_height(22), InputError);
}

TEST(Walls, NeighbourListNeverPairsWallWithWall) {
  Scene s = couette_box(0.1);
  add_lattice_walls(s);
  s.particles.add(Vec3(5, 3.05, 5), 1.0, 1.0);  // touches the bottom wall's lattice
  freeze_walls(s);
  NeighbourList nl(0.3, 0.1);
  nl.build(s.particles, s.box);
  const auto& off = nl.offsets();
  std::size_t with_free = 0;
  for (Index i = 0; i < s.particles.size(); ++i)
    for (auto k = off[i]; k < off[i + 1]; ++k) {
      const Index j = nl.partners()[static_cast<std::size_t>(k)];
      EXPECT_FALSE(s.particles.wall[i] != 0 && s.particles.wall[j] != 0) << i << " " << j;
      ++with_free;
    }
  EXPECT_GT(with_free, 0u);  // the free sphere is paired with the wall particles below it
}

// A sphere in the middle of the gap, beyond the lubrication range of the walls, relaxes
// exponentially to U(y): u(t) - U = (u0 - U) exp(-6 pi eta a t / m), to the integrator's
// first-order accuracy at dt << m / (6 pi eta a).
TEST(Walls, LoneSphereRelaxesToTheStreamingFlow) {
  for (const bool couette : {true, false}) {
    Scene s(Box(kL, kLy, kL), wall_flow(couette, 0.2));
    add_lattice_walls(s);
    const Index k = s.particles.add(Vec3(6, 7.5, 6), 1.0, 1.0);
    freeze_walls(s);
    auto pairs = pair_forces();
    s.forces = {pairs, std::make_shared<StokesDrag>()};
    test::integrate(s, implicit_squeeze(pairs));
    s.choose_time_step();
    const double tau = s.particles.mass[k] / (6 * pi);
    s.run(static_cast<Index>(std::ceil(25 * tau / s.dt())));
    const double U = s.flow().ux(s.particles.x[k].y());
    EXPECT_NEAR(s.particles.v[k].x(), U, 1e-9) << (couette ? "couette" : "channel");
    EXPECT_NEAR(s.particles.v[k].y(), 0.0, 1e-12);
    EXPECT_NEAR(s.particles.w[k].z(), -0.5 * s.flow().dux_dy(s.particles.x[k].y()), 1e-9);
    EXPECT_NEAR(s.particles.x[k].y(), 7.5, 1e-12);
  }
}

// Wall particles move rigidly at their prescribed velocity whatever the forces on them, and
// the force a wall records is minus the sum of the pair forces its particles exert on the
// suspension (drag off: the total force of the scene vanishes pair by pair).
TEST(Walls, WallsMoveRigidlyAndFeelMinusTheirForceOnTheSuspension) {
  for (const double v : {0.0, 0.15}) {
    Scene s = couette_box(v);
    add_lattice_walls(s);
    add_suspension(s, 4);
    freeze_walls(s);
    auto pairs = pair_forces();
    s.forces = {pairs};
    test::integrate(s, implicit_squeeze(pairs));
    s.choose_time_step();
    const std::vector<Vec3> x0 = s.particles.x;
    const Index steps = 400;
    double largest = 0;
    for (Index n = 0; n < steps; ++n) {
      s.run(1);
      const Observables o = s.observables();
      Vec3 on_suspension = Vec3::Zero();
      for (Index i = 0; i < s.particles.size(); ++i)
        if (s.particles.wall[i] == 0) on_suspension += s.particles.f[i];
      const Vec3 walls = o.wall_force_bottom + o.wall_force_top;
      largest = std::max(largest, walls.norm());
      EXPECT_LT((walls + on_suspension).norm(), 1e-12 * std::max(1.0, walls.norm())) << n;
    }
    EXPECT_GT(largest, 1e-6);  // the suspension did push on the walls
    for (Index i = 0; i < s.particles.size(); ++i) {
      if (s.particles.wall[i] == 0) continue;
      const double vx = s.particles.wall[i] == 1 ? -v : v;
      EXPECT_EQ(s.particles.v[i], Vec3(vx, 0, 0));
      EXPECT_EQ(s.particles.w[i], Vec3::Zero());
      Vec3 d = s.particles.x[i] - x0[static_cast<std::size_t>(i)];
      s.box.minimum_image(d);
      EXPECT_NEAR(d.x(), vx * s.time(), 1e-9);
      EXPECT_EQ(d.y(), 0.0);
      EXPECT_EQ(d.z(), 0.0);
    }
  }
}

// The suspension's momentum changes by dt times (drag - force on the walls) each step, to
// rounding: the wall stresses and the drag the run records close the momentum balance
// exactly, step by step (its time average is the steady state's balance).
TEST(Walls, SuspensionMomentumBalanceIsExact) {
  for (const bool couette : {true, false}) {
    Scene s(Box(kL, kLy, kL), wall_flow(couette, 0.2));
    add_lattice_walls(s);
    add_suspension(s, 4);
    freeze_walls(s);
    auto pairs = pair_forces();
    s.forces = {pairs, std::make_shared<StokesDrag>()};
    test::integrate(s, implicit_squeeze(pairs));
    s.choose_time_step();
    auto momentum = [&] {
      Vec3 P = Vec3::Zero();
      for (Index i = 0; i < s.particles.size(); ++i)
        if (s.particles.wall[i] == 0) P += s.particles.mass[i] * s.particles.v[i];
      return P;
    };
    const Vec3 P0 = momentum();
    Vec3 impulse = Vec3::Zero(), drag = Vec3::Zero();
    for (int n = 0; n < 600; ++n) {
      s.run(1);
      const Observables o = s.observables();
      impulse += s.dt() * (o.drag_force - o.wall_force_bottom - o.wall_force_top);
      drag += s.dt() * o.drag_force;
    }
    const Vec3 dP = momentum() - P0;
    EXPECT_GT(drag.norm(), 1e-4);
    EXPECT_LT((dP - impulse).norm(), 1e-11 * drag.norm())
        << dP.transpose() << " / " << impulse.transpose();
  }
}

// A sphere approaching a frozen wall particle feels the sphere-sphere squeeze force
// 6 pi eta (a_i a_j / (a_i + a_j))^2 v / h (SPEC §3.2), and the wall particle the opposite
// one; the implicit squeeze treats the wall as infinitely heavy: one step takes the
// approach speed from v to v / (1 + zeta dt / m), the sphere-plane-like limit of the pair
// solve with one inverse mass zero.
TEST(Walls, SqueezeAgainstAWallParticleIsTheSphereSphereLaw) {
  LubricationParams lub;
  lub.log_term = false;
  const double h = 0.02, v = 1e-3, ai = 1.0, aw = 1.4;
  {
    Scene s = couette_box(0.0);
    s.particles.add(Vec3(6, 1.5, 6), aw, 1.0);
    const Index k = s.particles.add(Vec3(6, 1.5 + aw + ai + h, 6), ai, 1.0);
    s.particles.make_wall(0, 1, Vec3::Zero());
    s.particles.v[k] = Vec3(0, -v, 0);
    s.forces = {std::make_shared<PairForces>(lub, std::nullopt, 0.3)};
    s.set_dt(1e-4);
    s.run(1);  // forces only: no integrator
    const double zeta = squeeze_coefficient(1.0, ai, aw, h);
    EXPECT_NEAR(zeta, 6 * pi * std::pow(ai * aw / (ai + aw), 2) / h, 1e-12 * zeta);
    EXPECT_NEAR(s.particles.f[k].y(), zeta * v, 1e-12 * zeta * v);
    EXPECT_NEAR(s.observables().wall_force_bottom.y(), -zeta * v, 1e-12 * zeta * v);
  }
  {
    Scene s = couette_box(0.0);
    s.particles.add(Vec3(6, 1.5, 6), aw, 1.0);
    const Index k = s.particles.add(Vec3(6, 1.5 + aw + ai + h, 6), ai, 1.0);
    s.particles.make_wall(0, 1, Vec3::Zero());
    s.particles.v[k] = Vec3(0, -v, 0);
    auto pairs = std::make_shared<PairForces>(lub, std::nullopt, 0.3);
    s.forces = {pairs};
    test::integrate(s, implicit_squeeze(pairs));
    const double dt = 1e-3;
    s.set_dt(dt);
    s.run(1);
    const double zeta = squeeze_coefficient(1.0, ai, aw, h);
    EXPECT_NEAR(s.particles.v[k].y(), -v / (1 + zeta * dt * s.particles.inv_mass[k]), 1e-12 * v);
    EXPECT_EQ(s.particles.v[0], Vec3::Zero());
  }
}

// A run with moving walls resumed from a checkpoint continues bitwise.
TEST(Walls, ResumeWithMovingWallsIsBitwise) {
  auto build = [] {
    Scene s = couette_box(0.25);
    add_lattice_walls(s);
    add_suspension(s, 4);
    freeze_walls(s);
    auto pairs = pair_forces();
    s.forces = {pairs, std::make_shared<StokesDrag>()};
    test::integrate(s, implicit_squeeze(pairs));
    s.set_sort_every(70);
    s.choose_time_step();
    return s;
  };
  Scene ref = build();
  ref.run(500);
  Scene first = build();
  first.run(230);
  const std::string file = test::unique_temp_path("walls_checkpoint.h5");
  save_checkpoint(first, file);
  Scene resumed = build();
  restore_checkpoint(resumed, file);
  resumed.run(270);
  ASSERT_EQ(resumed.step(), ref.step());
  for (Index i = 0; i < ref.particles.size(); ++i) {
    EXPECT_EQ(ref.particles.id[i], resumed.particles.id[i]);
    EXPECT_EQ(ref.particles.x[i], resumed.particles.x[i]) << i;
    EXPECT_EQ(ref.particles.v[i], resumed.particles.v[i]) << i;
    EXPECT_EQ(ref.particles.wall[i], resumed.particles.wall[i]) << i;
  }
  // A scene with other walls is refused.
  Scene other = couette_box(0.25);
  add_lattice_walls(other);
  add_suspension(other, 4);
  EXPECT_THROW(restore_checkpoint(other, file), InputError);
  std::filesystem::remove(file);
  std::filesystem::remove(previous_checkpoint_name(file));
}
