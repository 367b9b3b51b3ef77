// Rigid-rod dynamics (SPEC §3.4, §4): a lone rod in simple shear against the free-draining
// prediction; momentum and angular momentum of bodies under pair forces alone; members of one
// rod exert nothing on each other.
#include <gtest/gtest.h>

#include <random>

#include "bodies/rigid_body_integrator.hpp"
#include "forces/lubrication.hpp"
#include "helpers.hpp"

using namespace densus;

namespace {

Vec3 unwrapped(const Vec3& x, const Vec3i& image, const Box& box) {
  return x + (image.cast<double>().array() * box.edges().array()).matrix();
}

// Free-draining (bead) model of a rigid rod in a linear flow U(r) = U(R) + G (r - R), with
// G = E + [Omega x] (E the rate of strain, Omega = (1/2) curl U). Each member m at
// r_m = R + l_m p gets the drag F_m = zeta_t (U(r_m) - u_m), zeta_t = 6 pi eta a, with
// u_m = V + W x (l_m p), and the torque T_m = zeta_r (Omega - W), zeta_r = 8 pi eta a^3
// (SPEC §3.1). Without inertia the rod is force- and torque-free:
//   sum F_m = 0                      => V = U(R)            (sum l_m = 0),
//   sum l_m p x F_m + sum T_m = 0    => Lambda [p x G p - W_perp] + n zeta_r (Omega - W) = 0,
// with Lambda = zeta_t sum l_m^2 and W_perp = W - (W.p) p (since p x (W x p) = W_perp).
// Along p: W.p = Omega.p. Across p, with p x G p = p x E p + Omega_perp:
//   W = Omega + lambda p x (E p),   lambda = sum l_m^2 / (sum l_m^2 + (4/3) n_s a^2),
// so the axis obeys Jeffery's equation dp/dt = W x p = Omega x p + lambda (E p - (p.E p) p)
// with Bretherton shape factor lambda: 1 for point beads (a -> 0 at fixed l_m), less when the
// beads' own rotational drag 8 pi eta a^3 is counted (AR 3: lambda = 10/(10 + 20/3) = 0.6;
// AR 1.5: 0.5/(0.5 + 8/3) = 3/19). (Bead-model rods: e.g. Kim & Karrila, "Microhydrodynamics",
// ch. 3, and Jeffery, Proc. R. Soc. A 102, 161 (1922); here without hydrodynamic interactions
// between beads, as the engine has none.) For simple shear U_x = gammadot y, p in the x-y
// plane at angle theta from x: W_z = dtheta/dt = -(gammadot/2)(1 - lambda cos 2 theta), whose
// solution is tan(theta) = sqrt((1-lambda)/(1+lambda)) tan(psi), psi = psi_0 -
// (gammadot/2) sqrt(1 - lambda^2) t.
struct FreeDraining {
  double lambda, rate;
  Vec3 omega() const { return {0, 0, -0.5 * rate}; }
  Vec3 w(const Vec3& p) const {
    Eigen::Matrix3d E = Eigen::Matrix3d::Zero();
    E(0, 1) = E(1, 0) = 0.5 * rate;
    return omega() + lambda * p.cross(E * p);
  }
};

double shape_factor(const RodShape& s) {
  double sum = 0;
  for (const Vec3& d : s.member_offsets()) sum += d.squaredNorm();
  return sum / (sum + 4.0 / 3.0 * s.n_s * s.radius * s.radius);
}

struct LoneRod {
  Scene scene;
  explicit LoneRod(double rate)
      : scene(Box(20, 20, 20), std::make_shared<SimpleShear>(rate, 20.0)) {}
};

}  // namespace

TEST(RodDynamics, ShapeFactorValues) {
  EXPECT_NEAR(shape_factor(RodShape::preset(3.0)), 0.6, 1e-15);
  EXPECT_NEAR(shape_factor(RodShape::preset(1.5)), 3.0 / 19.0, 1e-15);
}

// The lone rod rotates as the free-draining model predicts: W(t) against W(p(t)) at every
// orientation it passes through (in-plane and out-of-plane starts), and the in-plane angle
// against the closed-form Jeffery orbit. Stokes number rho gammadot a^2/eta = 0.01: the rod's
// inertia makes W lag the prediction by about tau dW/dt ~ 2 lambda (gammadot/2) tau relative
// (tau ~ 0.2 the rod's slowest relaxation time), i.e. ~1e-3; the tolerances are 5x that.
TEST(RodDynamics, LoneRodInSimpleShearFollowsFreeDrainingModel) {
  const double rate = 0.01;
  for (const double ar : {1.5, 3.0}) {
    const RodShape shape = RodShape::preset(ar);
    const FreeDraining model{shape_factor(shape), rate};
    for (const bool in_plane : {true, false}) {
      LoneRod lr(rate);
      Scene& s = lr.scene;
      const Vec3 p0 =
          in_plane ? Vec3(std::cos(0.4), std::sin(0.4), 0) : Vec3(1, 0.5, 0.8).normalized();
      const Vec3 R(10, 10, 10);  // U(R) = 0 (SimpleShear is zero on the mid-plane)
      s.bodies.add_rod(s.particles, s.box, shape, R, Quat::FromTwoVectors(Vec3::UnitX(), p0), 1.0);
      s.bodies.set_velocity(0, Vec3::Zero(), model.w(p0));
      s.bodies.place_all_members(s.particles, s.box);
      s.forces = {std::make_shared<StokesDrag>()};
      test::integrate(s);
      const TimeStepLimits lim = s.choose_time_step();
      EXPECT_EQ(lim.limiting(), "drag");
      const double dt = s.dt();
      const double c = std::sqrt((1 + model.lambda) / (1 - model.lambda));
      const double psi0 = std::atan2(c * std::sin(0.4), std::cos(0.4));
      const auto chunk = static_cast<Index>(std::round(0.05 / (rate * dt)));  // strain 0.05
      double worst_w = 0, worst_theta = 0;
      for (int k = 0; k < 100; ++k) {  // to strain 5
        s.run(chunk);
        const Vec3 p = s.bodies.q[0] * Vec3::UnitX();
        worst_w = std::max(worst_w, (s.bodies.w[0] - model.w(p)).norm() / (0.5 * rate));
        if (in_plane) {
          EXPECT_NEAR(p.z(), 0, 1e-12);
          const double psi =
              psi0 - 0.5 * rate * std::sqrt(1 - model.lambda * model.lambda) * s.time();
          const Vec3 p_pred(std::cos(psi), std::sin(psi) / c, 0);
          worst_theta = std::max(worst_theta, std::abs(p.cross(p_pred.normalized()).z()));
        }
      }
      EXPECT_LT(worst_w, 5e-3) << "AR " << ar << (in_plane ? " in plane" : " out of plane");
      if (in_plane) {
        EXPECT_LT(worst_theta, 5e-3) << "AR " << ar;
      }
      // The centre of mass stays on the streamline through it.
      EXPECT_LT(s.bodies.v[0].norm(), 1e-3 * rate);
      RecordProperty("worst_w_ar" + std::to_string(ar) + (in_plane ? "_in" : "_out"),
                     std::to_string(worst_w));
      std::printf(
          "AR %.1f %s: lambda %.4f, dt %.3g, max |W - W_model|/(gammadot/2) = %.2e, "
          "max axis angle error %.2e\n",
          ar, in_plane ? "in-plane" : "out-of-plane", model.lambda, dt, worst_w, worst_theta);
    }
  }
}

namespace {

// Rods (AR 2 and 3) and free spheres clustered in the middle of a large still box, moving
// towards each other, so that they collide without any pair crossing the periodic boundary.
Scene colliding_cluster(std::uint64_t seed, bool tangential, bool lubrication,
                        std::shared_ptr<PairForces>& pairs) {
  Scene s(Box(40, 40, 40), std::make_shared<Sinusoidal>(0.0, 40.0));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const Vec3 c(20, 20, 20);
  int placed = 0;
  // Lattice sites 4.5 apart, jittered, so that nothing overlaps at the start.
  for (int ix = -1; ix <= 1; ++ix)
    for (int iy = -1; iy <= 1; ++iy)
      for (int iz = -1; iz <= 0; ++iz) {
        const Vec3 r = c + 4.5 * Vec3(ix, iy, iz + 0.5) + 0.2 * Vec3(u(rng), u(rng), u(rng));
        const Vec3 vel = -0.3 * (r - c) + 0.2 * Vec3(u(rng), u(rng), u(rng));
        if (placed % 3 == 2) {
          const Index i = s.particles.add(r, placed % 2 ? 1.4 : 1.0, 1.0);
          s.particles.v[i] = vel;
          s.particles.w[i] = Vec3(u(rng), u(rng), u(rng));
        } else {
          const RodShape shape = RodShape::preset(placed % 2 ? 2.0 : 1.5);
          const Quat q(Eigen::AngleAxisd(3 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
          const Index b = s.bodies.add_rod(s.particles, s.box, shape, r, q, 1.0);
          s.bodies.set_velocity(b, vel, 0.3 * Vec3(u(rng), u(rng), u(rng)));
        }
        ++placed;
      }
  s.bodies.place_all_members(s.particles, s.box);
  LubricationParams lub;
  lub.log_term = tangential;
  ContactParams con;
  con.mu_p = tangential ? 0.5 : 0.0;
  pairs = std::make_shared<PairForces>(lubrication ? std::optional(lub) : std::nullopt, con, 0.3);
  s.forces = {pairs};
  test::integrate(s);
  s.choose_time_step();
  return s;
}

// Total linear momentum and angular momentum about the origin, from the leapfrog state
// (positions at step n, velocities at n - 1/2): sum m x u + I w over free spheres and
// sum M R x V + L over bodies (unwrapped positions).
struct Momenta {
  Vec3 P = Vec3::Zero(), J = Vec3::Zero();
  double p_scale = 0, j_scale = 0;
};
Momenta momenta(const Scene& s) {
  Momenta m;
  const Particles& p = s.particles;
  for (Index i = 0; i < p.size(); ++i) {
    if (p.body[i] >= 0) continue;
    const Vec3 x = unwrapped(p.x[i], p.image[i], s.box);
    m.P += p.mass[i] * p.v[i];
    m.J += p.mass[i] * x.cross(p.v[i]) + p.inertia[i] * p.w[i];
    m.p_scale += p.mass[i] * p.v[i].norm();
    m.j_scale += p.mass[i] * x.norm() * p.v[i].norm() + p.inertia[i] * p.w[i].norm();
  }
  const RigidBodies& B = s.bodies;
  for (Index b = 0; b < B.size(); ++b) {
    const Vec3 x = unwrapped(B.x[b], B.image[b], s.box);
    m.P += B.mass[b] * B.v[b];
    m.J += B.mass[b] * x.cross(B.v[b]) + B.L[b];
    m.p_scale += B.mass[b] * B.v[b].norm();
    m.j_scale += B.mass[b] * x.norm() * B.v[b].norm() + B.L[b].norm();
  }
  return m;
}

std::vector<Vec3> unwrapped_positions(const Scene& s) {
  std::vector<Vec3> x;
  for (Index i = 0; i < s.particles.size(); ++i)
    x.push_back(unwrapped(s.particles.x[i], s.particles.image[i], s.box));
  return x;
}

// Total torque about the origin of the forces of the last step, sum x_m x f_m + t_m, with the
// positions x_m at which they were evaluated.
Vec3 total_torque(const Scene& s, const std::vector<Vec3>& x) {
  Vec3 t = Vec3::Zero();
  for (Index i = 0; i < s.particles.size(); ++i)
    t += x[static_cast<std::size_t>(i)].cross(s.particles.f[i]) + s.particles.t[i];
  return t;
}

}  // namespace

// Central pair forces only (squeeze lubrication, frictionless contact): the leapfrog with the
// rigid-body kick conserves sum M R x V + L exactly (to rounding), like sum m x v.
TEST(RodDynamics, CentralPairForcesConserveMomentumAndAngularMomentum) {
  // Squeeze lubrication + frictionless contact (the squeeze keeps them from touching), and
  // frictionless contact alone (they collide and touch).
  for (const bool lubrication : {true, false}) {
    std::shared_ptr<PairForces> pairs;
    Scene s = colliding_cluster(3, false, lubrication, pairs);
    ASSERT_GT(s.bodies.size(), 8);
    const Momenta m0 = momenta(s);
    Index max_contacts = 0;
    double max_virial = 0;
    // Long enough to collide (t ~ 3), short enough that nothing comes back through the
    // periodic boundary (angular momentum about the origin needs an isolated cluster).
    const auto steps = static_cast<int>(8.0 / s.dt());
    for (int k = 0; k < steps; ++k) {
      s.run(1);
      max_contacts = std::max(max_contacts, s.sums.contacts);
      max_virial = std::max(max_virial, (s.sums.virial_lubrication + s.sums.virial_contact).norm());
    }
    EXPECT_GT(max_virial, 1.0);  // they did interact
    if (!lubrication) {
      EXPECT_GT(max_contacts, 3);
    }
    const Momenta m1 = momenta(s);
    EXPECT_LT((m1.P - m0.P).norm(), 1e-13 * m0.p_scale);
    EXPECT_LT((m1.J - m0.J).norm(), 1e-12 * m0.j_scale);
    std::printf(
        "central forces (lubrication %d): |dP|/scale %.1e, |dJ|/scale %.1e, max "
        "contacts %lld\n",
        lubrication, (m1.P - m0.P).norm() / m0.p_scale, (m1.J - m0.J).norm() / m0.j_scale,
        static_cast<long long>(max_contacts));
  }
}

// With tangential forces (friction mu_p = 0.5, log shear lubrication) linear momentum stays
// exactly conserved; angular momentum does not, because SPEC §3 applies each tangential pair
// force at lever arms a_i and a_j (sum a_i + a_j) while the centres are r_ij = a_i + a_j + h
// apart: each pair's net torque about the origin is -h n x F_t. The integrator adds exactly
// the total torque: J(n+1) - J(n) = dt * sum_m (x_m x f_m + t_m) at every step.
TEST(RodDynamics, TangentialPairForcesConserveMomentumAndBookAngularMomentum) {
  for (const bool lubrication : {true, false}) {
    std::shared_ptr<PairForces> pairs;
    Scene s = colliding_cluster(5, true, lubrication, pairs);
    const Momenta m0 = momenta(s);
    Momenta prev = m0;
    double worst_book = 0, drift = 0;
    Index max_contacts = 0;
    // Long enough to collide (t ~ 3), short enough that nothing comes back through the
    // periodic boundary (angular momentum about the origin needs an isolated cluster).
    const auto steps = static_cast<int>(8.0 / s.dt());
    for (int k = 0; k < steps; ++k) {
      const std::vector<Vec3> x = unwrapped_positions(s);
      s.run(1);
      max_contacts = std::max(max_contacts, s.sums.contacts);
      const Vec3 torque = total_torque(s, x);  // forces of the step just taken
      const Momenta now = momenta(s);
      worst_book = std::max(worst_book, (now.J - prev.J - s.dt() * torque).norm());
      drift = std::max(drift, (now.J - m0.J).norm());
      prev = now;
    }
    if (!lubrication) {
      EXPECT_GT(max_contacts, 3);
    }
    const Momenta m1 = momenta(s);
    EXPECT_LT((m1.P - m0.P).norm(), 1e-13 * m0.p_scale);
    EXPECT_LT(worst_book, 1e-13 * m0.j_scale);
    EXPECT_GT(drift, 1e3 * worst_book);   // the lever-arm torque is really there...
    EXPECT_LT(drift, 1e-2 * m0.j_scale);  // ...and small (h, delta << a)
    std::printf(
        "tangential forces (lubrication %d): |dP|/scale %.1e, J bookkeeping %.1e, "
        "J drift/scale %.1e, max contacts %lld\n",
        lubrication, (m1.P - m0.P).norm() / m0.p_scale, worst_book / m0.j_scale, drift / m0.j_scale,
        static_cast<long long>(max_contacts));
  }
}

// The lever-arm statement above, pair by pair: for two rods whose nearest members are in
// lubrication range (log term on, frictionless), the total torque about the origin equals
// sum over pairs -h n x F_t, with F_t the tangential force the kernel gives.
TEST(RodDynamics, NetTorqueIsTheLeverArmMismatch) {
  Scene s(Box(30, 30, 30), std::make_shared<Sinusoidal>(0.0, 30.0));
  const RodShape shape = RodShape::preset(2.0);
  s.bodies.add_rod(s.particles, s.box, shape, Vec3(10, 10, 10), Quat::Identity(), 1.0);
  const Quat qy(Eigen::AngleAxisd(0.5 * pi, Vec3::UnitZ()));
  s.bodies.add_rod(s.particles, s.box, shape, Vec3(10.5, 13.2, 10.3), qy, 1.0);
  s.bodies.set_velocity(0, Vec3(0.1, -0.2, 0.3), Vec3(0.2, 0.1, -0.4));
  s.bodies.set_velocity(1, Vec3(-0.3, 0.1, 0.0), Vec3(0.0, 0.5, 0.1));
  s.bodies.place_all_members(s.particles, s.box);
  LubricationParams lub;
  auto pairs = std::make_shared<PairForces>(lub, ContactParams{}, 0.3);
  s.forces = {pairs};
  test::integrate(s);
  s.set_dt(1e-12);  // one evaluation, (almost) no motion
  const Particles before = s.particles;
  const std::vector<Vec3> x = unwrapped_positions(s);
  s.run(1);
  Vec3 expected = Vec3::Zero();
  int active = 0;
  for (Index i = 0; i < 3; ++i)
    for (Index j = 3; j < 6; ++j) {
      const Vec3 d = before.x[j] - before.x[i];
      const PairGeometry g =
          make_pair_geometry(d, d.norm(), before.v[j] - before.v[i], before.radius[i],
                             before.radius[j], before.w[i], before.w[j]);
      PairForce f;
      if (!lubrication_force(lub, g, f)) continue;
      ++active;
      const Vec3 ft = f.f_i - f.f_i.dot(g.n) * g.n;
      expected += -g.h * g.n.cross(ft);
    }
  EXPECT_GE(active, 2);
  const Vec3 got = total_torque(s, x);
  EXPECT_GT(expected.norm(), 1e-3);
  EXPECT_NEAR((got - expected).norm(), 0, 1e-11 * (1 + expected.norm()));
}

// Members of one rod exert nothing on each other: no pair of them is listed, and a lone rod
// (its members overlapping by construction), translating and spinning with every pair force
// on, feels no force or torque.
TEST(RodDynamics, MembersOfOneRodExertNothingOnEachOther) {
  Scene s = test::still_scene(30);
  for (const double ar : {1.5, 2.0, 3.0})
    s.bodies.add_rod(s.particles, s.box, RodShape::preset(ar), Vec3(10, 10 * ar - 5, 10),
                     Quat(Eigen::AngleAxisd(ar, Vec3(1, 2, 3).normalized())), 1.0);
  for (Index b = 0; b < 3; ++b)
    s.bodies.set_velocity(b, Vec3(0.1, 0.2, -0.1), Vec3(0.3, -0.5, 0.2));
  s.bodies.place_all_members(s.particles, s.box);
  auto pairs =
      std::make_shared<PairForces>(LubricationParams{}, ContactParams{7000, 7000, 0.5}, 0.3);
  s.forces = {pairs, std::make_shared<test::StressRequest>()};
  test::integrate(s);
  s.set_dt(1e-4);
  for (int k = 0; k < 100; ++k) {
    s.run(1);
    EXPECT_EQ(pairs->neighbours().pair_count(), 0u);
    for (Index i = 0; i < s.particles.size(); ++i) {
      EXPECT_EQ(s.particles.f[i], Vec3::Zero());
      EXPECT_EQ(s.particles.t[i], Vec3::Zero());
      EXPECT_EQ(s.particles.stress_contact[i], Mat3::Zero());
    }
  }
  // Free motion: V constant, L constant, members rigidly attached.
  EXPECT_NEAR((s.bodies.v[1] - Vec3(0.1, 0.2, -0.1)).norm(), 0, 1e-15);
  for (Index b = 0; b < 3; ++b)
    for (Index k = 1; k < s.bodies.count[b]; ++k) {
      Vec3 d = s.particles.x[s.bodies.first[b] + k] - s.particles.x[s.bodies.first[b] + k - 1];
      s.box.minimum_image(d);
      EXPECT_NEAR(d.norm(), 1.0, 1e-12);
    }
  // Free spheres next to a rod's members do interact (the exclusion is per body only).
  const Index i = s.particles.add(s.particles.x[0] + Vec3(0, 0, 2.1), 1.0, 1.0);
  pairs->update_neighbours(s);
  EXPECT_GT(pairs->neighbours().pair_count(), 0u);
  (void)i;
}

TEST(RodDynamics, IntegratorUpdatesBodiesAfterVelocityVerlet) {
  // The order is the integrator's own: VelocityVerlet (free spheres, the images' offset that
  // the bodies' wrap uses), then the bodies, in scenes that have any.
  Scene s = test::still_scene(20);
  s.bodies.add_rod(s.particles, s.box, RodShape::preset(2.0), Vec3(10, 10, 10), Quat::Identity(),
                   1.0);
  s.forces = {std::make_shared<StokesDrag>()};
  test::integrate(s);
  const auto steps = s.integrator()->advance_steps(s);
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(steps[0]->name(), "VelocityVerlet");
  EXPECT_EQ(steps[1]->name(), "RigidBodyIntegrator");
  Scene spheres = test::still_scene(20);
  spheres.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  EXPECT_EQ(s.integrator()->advance_steps(spheres).size(), 1u);
}
