// The squeeze lubrication integrated pair by pair (LubricationSplitting, SPEC §4) against
// what is known exactly: one pair's decay and terminal velocity, momentum, energy, the
// explicit integrator at small dt, rigid bodies, and the engine-order checks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "bodies/rigid_body_integrator.hpp"
#include "helpers.hpp"

using namespace densus;

namespace {
using Scheme = LubricationSplitting::Scheme;

// Pushes particle 0 along +x and particle 1 along -x with force F (they squeeze together).
class PushTogether final : public Engine {
 public:
  explicit PushTogether(double f) : f_(f) {}
  std::string name() const override { return "PushTogether"; }
  void apply(Scene& s) override {
    s.particles.f[0].x() += f_;
    s.particles.f[1].x() -= f_;
  }

 private:
  double f_;
};

LubricationParams squeeze_only() {
  LubricationParams lub;
  lub.log_term = false;
  return lub;
}

// Two unit spheres overlapping by 0.1 (deep on the h_c plateau: zeta constant), lubrication
// only, sphere 1 approaching at 1e-3.
struct PlateauPair {
  Scene s = test::still_scene(20);
  std::shared_ptr<PairForces> pairs;
  double zeta, kinv;
  PlateauPair(Scheme scheme, double push) {
    s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
    s.particles.add(Vec3(11.9, 10, 10), 1.0, 1.0);
    s.particles.v[1].x() = -1e-3;
    pairs = std::make_shared<PairForces>(squeeze_only(), std::nullopt);
    s.forces = {pairs};
    if (push != 0) s.forces.push_back(std::make_shared<PushTogether>(push));
    test::integrate(s, std::make_shared<LubricationSplitting>(pairs, scheme));
    zeta = squeeze_coefficient(1.0, 1.0, 1.0, 1e-3);
    kinv = 2 * s.particles.inv_mass[0];
  }
  double vn() const { return s.particles.v[1].x() - s.particles.v[0].x(); }
};
}  // namespace

TEST(LubricationSplitting, LonePairDecaysExactlyInOneStepAtAnyDt) {
  for (const double dt : {1e-4, 1.2e-3, 1e-2, 1.0}) {
    PlateauPair be(Scheme::Implicit, 0.0), sh(Scheme::Shardlow, 0.0);
    be.s.set_dt(dt);
    sh.s.set_dt(dt);
    be.s.run(1);
    sh.s.run(1);
    const double zk = be.zeta * be.kinv * dt;
    // Backward Euler: vn / (1 + zeta k dt); exact: vn exp(-zeta k dt). Both contract for any
    // dt (the explicit update 1 - zeta k dt grows once zeta k dt > 2: 5.4 at dt = 1.2e-3).
    EXPECT_NEAR(be.vn(), -1e-3 / (1 + zk), 1e-13) << "dt " << dt;
    EXPECT_NEAR(sh.vn(), -1e-3 * std::exp(-zk), 1e-13) << "dt " << dt;
    // Momentum: the pair's impulses cancel.
    EXPECT_NEAR(be.s.particles.v[0].x() + be.s.particles.v[1].x(), -1e-3, 1e-15);
    EXPECT_NEAR(sh.s.particles.v[0].x() + sh.s.particles.v[1].x(), -1e-3, 1e-15);
  }
}

TEST(LubricationSplitting, ImplicitKeepsTheTerminalVelocityOfAPushedPairShardlowLowersIt) {
  // Steady force F pushing the pair together: overdamped terminal approach speed F / zeta.
  const double f = 1.0, dt = 1.2e-3;
  PlateauPair be(Scheme::Implicit, f), sh(Scheme::Shardlow, f);
  be.s.set_dt(dt);
  sh.s.set_dt(dt);
  be.s.run(300);
  sh.s.run(300);
  const double terminal = -f / be.zeta;
  EXPECT_NEAR(be.vn() / terminal, 1.0, 1e-9);
  const double x = be.zeta * be.kinv * dt;
  EXPECT_NEAR(sh.vn() / terminal, x * std::exp(-x) / (1 - std::exp(-x)), 1e-9);
  EXPECT_LT(sh.vn() / terminal, 0.25);  // ~5x too slow at the contact-limited step

  // The explicit integrator at its own (lubrication-limited) step also gets F / zeta.
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.particles.add(Vec3(11.9, 10, 10), 1.0, 1.0);
  s.forces = {std::make_shared<PairForces>(squeeze_only(), std::nullopt),
              std::make_shared<PushTogether>(f)};
  test::integrate(s);
  s.choose_time_step();
  s.run(2000);
  EXPECT_NEAR((s.particles.v[1].x() - s.particles.v[0].x()) / terminal, 1.0, 1e-9);
}

namespace {
// Dense frictional packing in a still fluid with random velocities, no drag.
Scene random_cluster(Index n, double phi, std::uint64_t seed) {
  PackingParams pp;
  pp.phi = phi;
  pp.seed = seed;
  const Box box = box_for_particles(n, pp, Vec3(1, 1, 1));
  const Packing pk = random_packing(box, n, pp);
  Scene s(pk.box, std::make_shared<Sinusoidal>(0.0, pk.box.edges().y()));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 0.05);
  for (std::size_t i = 0; i < pk.x.size(); ++i) {
    const Index k = s.particles.add(pk.x[i], pk.radius[i], 1.0, pk.species[i]);
    s.particles.v[k] = Vec3(g(rng), g(rng), g(rng));
  }
  return s;
}

Vec3 momentum(const Scene& s) {
  Vec3 m = Vec3::Zero();
  for (Index i = 0; i < s.particles.size(); ++i) m += s.particles.mass[i] * s.particles.v[i];
  return m;
}

double kinetic_energy(const Scene& s) {
  double e = 0;
  for (Index i = 0; i < s.particles.size(); ++i)
    e += 0.5 * s.particles.mass[i] * s.particles.v[i].squaredNorm();
  return e;
}
}  // namespace

TEST(LubricationSplitting, ConservesMomentumAndNeverHeatsADenseCluster) {
  for (const Scheme scheme : {Scheme::Implicit, Scheme::Shardlow}) {
    Scene s = random_cluster(300, 0.55, 3);
    auto pairs = std::make_shared<PairForces>(squeeze_only(), std::nullopt);
    s.forces = {pairs};
    test::integrate(s, std::make_shared<LubricationSplitting>(pairs, scheme));
    s.set_dt(5e-3);  // 25x the explicit limit
    const Vec3 p0 = momentum(s);
    double e = kinetic_energy(s);
    const double e0 = e;
    for (int k = 0; k < 50; ++k) {
      s.run(1);
      const double now = kinetic_energy(s);
      EXPECT_LE(now, e * (1 + 1e-12)) << LubricationSplitting::scheme_name(scheme) << " step " << k;
      e = now;
    }
    EXPECT_LT(e, 0.9 * e0);  // the squeeze did dissipate
    EXPECT_NEAR((momentum(s) - p0).norm(), 0, 1e-13 * (1 + p0.norm()));
  }
}

TEST(LubricationSplitting, GaussSeidelPassesConvergeToTheBackwardEulerSolution) {
  // A dense sheared suspension has connected networks of plateau pairs: one pass is not the
  // implicit solution, more passes converge to it.
  double previous = INFINITY;
  for (const double tolerance : {0.3, 1e-3, 1e-9}) {
    auto sys = test::sheared_packing(300, 0.56, 0.2, 0.05, 2, false, "explicit");
    auto split =
        std::make_shared<LubricationSplitting>(sys.pairs, Scheme::Implicit, tolerance, 10000);
    test::integrate(sys.scene, split);
    sys.scene.choose_time_step();
    sys.scene.run(200);
    const double r = split->residual(sys.scene);
    EXPECT_LT(r, previous) << "tolerance " << tolerance;
    previous = r;
    if (tolerance == 1e-9) {
      EXPECT_LT(r, 1e-6);
    }
  }
}

TEST(LubricationSplitting, MatchesTheExplicitIntegratorAtSmallDt) {
  // Same start, dt = 2e-5 (10x below the explicit limit, zeta k dt <= 0.05): the schemes
  // differ by O(dt) per unit time.
  auto ex = test::sheared_packing(150, 0.55, 0.2, 0.01, 4, true, "explicit");
  auto im = test::sheared_packing(150, 0.55, 0.2, 0.01, 4, true, "implicit");
  ex.scene.set_dt(2e-5);
  im.scene.set_dt(2e-5);
  ex.scene.run(2000);
  im.scene.run(2000);
  double worst = 0, scale = 0;
  for (Index i = 0; i < ex.scene.particles.size(); ++i) {
    const Vec3 u = ex.scene.flow().velocity(ex.scene.particles.x[i]);
    worst = std::max(worst, (ex.scene.particles.v[i] - im.scene.particles.v[i]).norm());
    scale = std::max(scale, (ex.scene.particles.v[i] - u).norm());
  }
  EXPECT_GT(scale, 1e-4);
  EXPECT_LT(worst, 0.02 * scale);
  // The stresses, squeeze part included, agree as well.
  const Observables oe = ex.scene.observables(), oi = im.scene.observables();
  EXPECT_NEAR(oi.pressure / oe.pressure, 1.0, 0.02);
  EXPECT_NEAR(oi.stress_lubrication(0, 1) / oe.stress_lubrication(0, 1), 1.0, 0.02);
}

TEST(LubricationSplitting, RigidBodyPairRelaxesWithItsEffectiveMassIncludingRotation) {
  // Rod A along x (members at x = 9, 10, 11), rod B along z above A's end member, 5e-4 away
  // (plateau): the only pair within h_out = 0.1. The impulse along y at A's end member spins
  // A about z, so A's inverse mass along n is 1/M + (r x n).I^-1(r x n), r = (1, 0, 0).
  Scene s = test::still_scene(30);
  const RodShape shape = RodShape::preset(2.0);
  s.bodies.add_rod(s.particles, s.box, shape, Vec3(10, 10, 10), Quat::Identity(), 1.0);
  const Quat along_z(Eigen::AngleAxisd(-0.5 * pi, Vec3::UnitY()));
  s.bodies.add_rod(s.particles, s.box, shape, Vec3(11, 12.0005, 10), along_z, 1.0);
  s.bodies.set_velocity(1, Vec3(0, -1e-3, 0), Vec3::Zero());
  s.bodies.place_all_members(s.particles, s.box);
  LubricationParams lub = squeeze_only();
  lub.h_out = 0.1;
  auto pairs = std::make_shared<PairForces>(lub, std::nullopt);
  s.forces = {pairs};
  test::integrate(s, std::make_shared<LubricationSplitting>(pairs, Scheme::Implicit));
  const double dt = 1.2e-3;
  s.set_dt(dt);
  s.run(1);
  ASSERT_EQ(pairs->squeeze_pairs().size(), 1u);
  const Vec3 rn = Vec3(1, 0, 0).cross(Vec3(0, 1, 0));
  const Eigen::Matrix3d ia = s.bodies.inertia_lab(0).inverse();
  const double kinv = 2 / s.bodies.mass[0] + rn.dot(ia * rn);
  const double zeta = squeeze_coefficient(1.0, 1.0, 1.0, 1e-3);
  const double expected = -1e-3 / (1 + zeta * kinv * dt);
  // Members 2 (A's end) and 4 (B's centre); after the step A spins about z.
  const double vn = s.particles.v[4].y() - s.particles.v[2].y();
  EXPECT_NEAR(vn / expected, 1.0, 1e-4);
  EXPECT_GT(std::abs(s.bodies.w[0].z()), 1e-6);
  // Linear momentum of the two rods is conserved.
  EXPECT_NEAR((s.bodies.mass[0] * s.bodies.v[0] + s.bodies.mass[1] * s.bodies.v[1] -
               s.bodies.mass[1] * Vec3(0, -1e-3, 0))
                  .norm(),
              0, 1e-16);
}

TEST(LubricationSplitting, EngineOrderIsChecked) {
  auto make = [](bool with_split_engine, bool split_first) {
    Scene s = test::still_scene(20);
    s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
    s.particles.add(Vec3(12.1, 10, 10), 1.0, 1.0);
    auto pairs = std::make_shared<PairForces>(LubricationParams{}, ContactParams{});
    auto split = std::make_shared<LubricationSplitting>(pairs);
    // The structure orders the step; what can still be wrong: split squeeze pairs that
    // nothing takes, a splitting run as an engine of its own (not the integrator's), and a
    // splitting made with a pair engine that is not the scene's.
    if (!with_split_engine) {
      s.forces = {pairs};
      s.pair_state().set_squeeze_split({true, 1.0});
    } else if (split_first) {
      s.forces = {split, pairs};
      test::integrate(s);
    } else {
      s.forces = {std::make_shared<PairForces>(LubricationParams{}, ContactParams{}),
                  std::make_shared<StokesDrag>()};
      test::integrate(s, split);
    }
    s.set_dt(1e-3);
    return s;
  };
  Scene missing = make(false, false);
  EXPECT_THROW(missing.run(2), InputError);  // the squeeze would be lost silently
  Scene first = make(true, true);
  EXPECT_THROW(first.run(1), InputError);
  Scene drag_after = make(true, false);
  EXPECT_THROW(drag_after.run(1), InputError);
  EXPECT_THROW(LubricationSplitting(nullptr), InputError);
  EXPECT_THROW(LubricationSplitting(std::make_shared<PairForces>(std::nullopt, ContactParams{})),
               InputError);
  EXPECT_THROW(LubricationSplitting::scheme_from_name("rk4"), InputError);
}

TEST(LubricationSplitting, TimeStepIsContactLimitedWithTheLogTermFarBelow) {
  for (const bool log_term : {false, true}) {
    auto sys = test::sheared_packing(100, 0.5, 0.2, 0.01, 1, log_term, "implicit");
    const TimeStepLimits lim = sys.scene.time_step_limits();
    EXPECT_EQ(lim.limiting(), "contact");
    EXPECT_NEAR(lim.chosen(), lim.contact, 0);
    if (log_term) {
      EXPECT_GT(lim.lubrication, 2 * lim.contact);  // explicit log term: 0.45 m_t / zeta_t = 2.5x
    } else {
      EXPECT_TRUE(std::isinf(lim.lubrication));
    }
  }
}

TEST(LubricationSplitting, DenseShearStartUpMatchesExplicitAtTheContactLimitedStep) {
  // Start-up of a dense frictional suspension (N 300, phi 0.56, mu_p 0.2, shear rate 0.05) over
  // 1.6 time units: contacts form and P builds up. The explicit integrator at 2e-4 and 5e-5
  // agree (Z 1.11, P 0.875); the implicit one at its automatic step (4.89e-3) and at 2x that
  // must too (measured: within 0.3 % from 1.22e-3 to 9.8e-3). With an unconverged solve (2 passes
  // from zero) it gave Z 1.43, P 0.98 at 1.22e-3: too soft a squeeze. Shardlow's splitting at its
  // automatic step (1.22e-3) is 2 % off in Z and 4 % in P (and 15 % in P at 2.45e-3).
  auto run = [](const std::string& integrator, double dt_multiple) {
    auto sys = test::sheared_packing(300, 0.56, 0.2, 0.05, 2, false, integrator);
    sys.scene.set_dt(dt_multiple * sys.scene.dt());
    sys.scene.run(static_cast<Index>(std::lround(1.6 / sys.scene.dt())));
    return sys.scene.observables();
  };
  const Observables ex = run("explicit", 1.0);
  EXPECT_GT(ex.contact_number, 0.8);
  for (const double multiple : {0.5, 1.0, 2.0}) {
    const Observables im = run("implicit", multiple);
    EXPECT_NEAR(im.contact_number / ex.contact_number, 1.0, 0.01) << multiple;
    EXPECT_NEAR(im.pressure / ex.pressure, 1.0, 0.01) << multiple;
    EXPECT_NEAR(im.mu / ex.mu, 1.0, 0.01) << multiple;
  }
  const Observables sh = run("shardlow", 1.0);
  EXPECT_NEAR(sh.contact_number / ex.contact_number, 1.0, 0.04);
  EXPECT_NEAR(sh.pressure / ex.pressure, 1.0, 0.06);
}

TEST(LubricationSplitting, RodMemberWrappedAcrossTheShearedBoundaryUsesItsImageVelocity) {
  // A rod along y whose centre sits just below the sheared boundary (y = Ly) and whose end
  // member is wrapped to y ~ 0.6, so that member's stored velocity is in its image's frame
  // (shifted by -u_LE = -rate Ly); a free sphere next to that member, 0.01 away along
  // (1, 1, 0)/sqrt(2). At a tiny dt the implicit impulse must be the explicit squeeze force
  // times dt: with the body's own velocity for the member (the bug this test keeps fixed)
  // the pair saw a normal velocity off by u_LE n_x and blew up rod simple-shear runs.
  const double rate = 0.1, l = 20;
  auto make = [&](bool split) {
    Scene s(Box(l, l, l), std::make_shared<SimpleShear>(rate, l));
    const RodShape shape = RodShape::preset(2.0);
    const Quat along_y(Eigen::AngleAxisd(0.5 * pi, Vec3::UnitZ()));
    s.bodies.add_rod(s.particles, s.box, shape, Vec3(10, 19.6, 10), along_y, 1.0);
    s.bodies.set_velocity(0, Vec3(s.flow().ux(19.6), 0, 0), Vec3::Zero());
    s.bodies.place_all_members(s.particles, s.box);
    Index wrapped = -1;
    for (Index i = 0; i < s.particles.size(); ++i)
      if (s.particles.x[i].y() < 5) wrapped = i;
    EXPECT_GE(wrapped, 0);
    const Vec3 n = Vec3(1, 1, 0).normalized();
    const Vec3 at = s.particles.x[wrapped] + 2.01 * n;
    const Index sphere = s.particles.add(at, 1.0, 1.0);
    s.particles.v[sphere].x() = s.flow().ux(at.y());
    auto pairs = std::make_shared<PairForces>(squeeze_only(), std::nullopt);
    s.forces = {pairs};
    if (split) test::solve_squeeze_only(s, std::make_shared<LubricationSplitting>(pairs));
    s.set_dt(1e-7);
    s.run(1);
    if (split) {
      EXPECT_EQ(pairs->squeeze_pairs().size(), 1u);
    }
    return std::make_pair(s.particles.f[sphere], s.particles.v[wrapped].x());
  };
  const auto [f_explicit, v_member] = make(false);
  const auto [f_split, v_member2] = make(true);
  // The member's stored velocity is in the image frame: body velocity - rate Ly.
  EXPECT_NEAR(v_member, rate * (19.6 - 0.5 * l) - rate * l, 1e-12);
  EXPECT_GT(f_explicit.norm(), 1.0);
  EXPECT_NEAR((f_split - f_explicit).norm() / f_explicit.norm(), 0, 1e-3);
}
