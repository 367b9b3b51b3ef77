// LAMMPS lubricate/poly's squeeze form (LubricationParams::ambient_strain, SPEC §3.2
// variant): the squeeze acts on v_n - h n.E.n, h the true gap, n.E.n of the imposed flow at
// the pair's mid-point. Checked against the formula written out here, through the pair loop
// (explicit force) and through the implicit splitting, inside the box and across the
// Lees-Edwards boundary, in simple shear and in the sinusoidal flow.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "helpers.hpp"

using namespace densus;

namespace {
constexpr double kRate = 0.3, kL = 20.0;

struct Pair {
  Vec3 xi, xj;  // stored positions (xj may be across a boundary)
  Vec3 vi = Vec3::Zero(), vj = Vec3::Zero(), wi = Vec3::Zero(), wj = Vec3::Zero();
  double ai = 1.0, aj = 1.4;
};

// How the squeeze is integrated: explicit force, or backward Euler by LubricationSplitting.
enum class Path { Explicit, Implicit };

// Forces on the two particles after one step of PairForces (squeeze only) [+ implicit
// splitting]; no integrator, so the state does not move.
std::array<Vec3, 2> pair_forces(std::shared_ptr<Flow> flow, const Pair& q, bool ambient,
                                Path path = Path::Explicit, double dt = 1e-3, double offset = 0.0) {
  Scene s(Box(kL, kL, kL), std::move(flow));
  s.box.set_le_offset(offset);
  s.particles.add(q.xi, q.ai, 1.0);
  s.particles.add(q.xj, q.aj, 1.0);
  s.particles.v[0] = q.vi;
  s.particles.v[1] = q.vj;
  s.particles.w[0] = q.wi;
  s.particles.w[1] = q.wj;
  LubricationParams lub;
  lub.log_term = false;
  lub.ambient_strain = ambient;
  auto pairs = std::make_shared<PairForces>(lub, std::nullopt);
  // Both forms from the same (generic) loop, so that where they agree they agree exactly; the
  // fast loop of the default form is checked against it in test_pair_batch.cpp.
  pairs->set_fast_path(false);
  s.forces = {pairs};
  if (path == Path::Implicit)
    test::solve_squeeze_only(s, std::make_shared<LubricationSplitting>(pairs));
  s.set_dt(dt);
  s.run(1);
  EXPECT_EQ(s.particles.t[0].norm(), 0.0);  // squeeze only: no torque
  return {s.particles.f[0], s.particles.f[1]};
}

// The squeeze force on i written out (SPEC §3.2, eta = 1, h_c = 1e-3 a'): zeta(h_eff)
// (v_n - h nEn) n, with d = r_j - r_i (image) and dv = u_j - u_i (image velocity); the
// rotations have no normal part. nEn = 0 gives the default form.
Vec3 formula(const Pair& q, const Vec3& d, const Vec3& dv, double nEn) {
  const double r = d.norm(), h = r - q.ai - q.aj;
  const Vec3 n = d / r;
  const double h_eff = std::max(h, 1e-3 * std::min(q.ai, q.aj));
  const double ared = q.ai * q.aj / (q.ai + q.aj);
  const double zeta = 6 * pi * ared * ared / h_eff;
  return zeta * (dv.dot(n) - h * nEn) * n;
}

double zeta_of(const Pair& q, const Vec3& d) {
  const double h = d.norm() - q.ai - q.aj;
  const double ared = q.ai * q.aj / (q.ai + q.aj);
  return 6 * pi * ared * ared / std::max(h, 1e-3 * std::min(q.ai, q.aj));
}

// 1/m_i + 1/m_j at density 1.
double inverse_masses(const Pair& q) {
  return 3 / (4 * pi * q.ai * q.ai * q.ai) + 3 / (4 * pi * q.aj * q.aj * q.aj);
}

std::shared_ptr<Flow> shear() { return std::make_shared<SimpleShear>(kRate, kL); }

// Pair along the unit vector `dir` at gap h inside the box, with generic velocities.
Pair interior_pair(const Vec3& dir, double h) {
  Pair q;
  q.xi = Vec3(9.0, 8.5, 10.0);
  q.xj = q.xi + (q.ai + q.aj + h) * dir.normalized();
  q.vi = Vec3(0.013, -0.021, 0.007);
  q.vj = Vec3(-0.017, 0.011, 0.019);
  q.wi = Vec3(0.05, -0.02, 0.03);
  q.wj = Vec3(-0.01, 0.04, 0.02);
  return q;
}

void expect_vec_near(const Vec3& a, const Vec3& b, double rel, const char* what) {
  EXPECT_LE((a - b).norm(), rel * b.norm())
      << what << ": " << a.transpose() << " vs " << b.transpose();
}

const Vec3 kGeneric = Vec3(0.6, 0.7, 0.39);  // n_x n_y != 0
}  // namespace

TEST(AmbientStrain, SqueezeOnNormalVelocityRelativeToTheImposedStrainAcrossTheGap) {
  // Outside the plateau, on it (h_eff = h_c a' but the strain term uses the true h) and in
  // overlap (h < 0: the term changes sign).
  for (const double h : {0.1, 5e-4, -0.01}) {
    const Pair q = interior_pair(kGeneric, h);
    const Vec3 d = q.xj - q.xi, dv = q.vj - q.vi, n = d.normalized();
    const double nEn = kRate * n.x() * n.y();
    const auto amb = pair_forces(shear(), q, true);
    const auto def = pair_forces(shear(), q, false);
    expect_vec_near(amb[0], formula(q, d, dv, nEn), 1e-12, "ambient");
    expect_vec_near(def[0], formula(q, d, dv, 0.0), 1e-12, "default");
    // Newton's third law, exactly.
    EXPECT_EQ((amb[0] + amb[1]).norm(), 0.0);
    EXPECT_EQ((def[0] + def[1]).norm(), 0.0);
    // The two forms differ by -zeta h nEn n: large enough here to be seen.
    const Vec3 diff = amb[0] - def[0];
    expect_vec_near(diff, -zeta_of(q, d) * h * nEn * n, 1e-9, "difference");
    EXPECT_GT(diff.norm(), 1e-3 * def[0].norm()) << "h " << h;
  }
}

TEST(AmbientStrain, NoCorrectionWhenTheLineOfCentresIsAlongAnAxis) {
  // n.E.n = rate n_x n_y vanishes for n along x, y or z: both forms agree exactly.
  for (const Vec3& dir :
       {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(0, 1, 1), Vec3(1, 0, 1)}) {
    const Pair q = interior_pair(dir, 0.05);
    const auto amb = pair_forces(shear(), q, true);
    const auto def = pair_forces(shear(), q, false);
    EXPECT_EQ(amb[0], def[0]) << dir.transpose();
    EXPECT_GT(def[0].norm(), 0.0);
  }
}

TEST(AmbientStrain, SurfacesMovingWithTheFlowFeelNoSqueezeAffineCentresDo) {
  const auto flow = shear();
  const double h = 0.05;
  Pair q = interior_pair(kGeneric, h);
  const Vec3 d = q.xj - q.xi, n = d.normalized();
  const double nEn = kRate * n.x() * n.y();
  const double zeta = zeta_of(q, d);
  q.wi = q.wj = flow->rotation(q.xi);  // Omega: uniform in simple shear
  // The facing surface points move with the imposed flow: the gap changes at h n.E.n, the
  // ambient form sees no squeeze; the default form resists that change.
  q.vi = flow->velocity(q.xi + q.ai * n);
  q.vj = flow->velocity(q.xj - q.aj * n);
  auto amb = pair_forces(flow, q, true);
  auto def = pair_forces(flow, q, false);
  EXPECT_LE(amb[0].norm(), 1e-13 * def[0].norm());
  expect_vec_near(def[0], zeta * h * nEn * n, 1e-10, "default, surfaces affine");
  // Centres with the flow (u = U(x), w = Omega): the gap changes at r n.E.n, of which the
  // ambient form removes the fluid's own h n.E.n, leaving the rigid spheres' (a_i + a_j)
  // n.E.n: lubricate/poly's R_FE:E pair term. The default form resists all of r n.E.n.
  q.vi = flow->velocity(q.xi);
  q.vj = flow->velocity(q.xj);
  amb = pair_forces(flow, q, true);
  def = pair_forces(flow, q, false);
  expect_vec_near(amb[0], zeta * (q.ai + q.aj) * nEn * n, 1e-10, "ambient, centres affine");
  expect_vec_near(def[0], zeta * d.norm() * nEn * n, 1e-10, "default, centres affine");
}

TEST(AmbientStrain, ImplicitSplittingSolvesTheSameLawByBackwardEuler) {
  for (const double h : {0.1, 5e-4}) {
    const Pair q = interior_pair(kGeneric, h);
    const Vec3 d = q.xj - q.xi, dv = q.vj - q.vi, n = d.normalized();
    const double nEn = kRate * n.x() * n.y();
    const double kinv = inverse_masses(q);
    const double dt = 2.45e-3;  // implicit automatic step: zeta kinv dt ~ 15 on the plateau
    const double zdt = zeta_of(q, d) * dt;
    for (const bool ambient : {true, false}) {
      // One lone pair, no other force: the impulse J = zeta dt v' uses the end-of-step squeeze
      // velocity v' = v_n - h nEn - kinv J, so J = zeta dt (v_n - h nEn) / (1 + zeta dt kinv).
      const Vec3 exact = formula(q, d, dv, ambient ? nEn : 0.0) / (1 + zdt * kinv);
      const auto f = pair_forces(shear(), q, ambient, Path::Implicit, dt);
      expect_vec_near(f[0], exact, 1e-10, ambient ? "implicit ambient" : "implicit default");
      EXPECT_LE((f[0] + f[1]).norm(), 1e-15 * f[0].norm());
      // At a tiny step backward Euler is the explicit force.
      const auto tiny = pair_forces(shear(), q, ambient, Path::Implicit, 1e-12);
      const auto expl = pair_forces(shear(), q, ambient, Path::Explicit, 1e-12);
      expect_vec_near(tiny[0], expl[0], 1e-7, "implicit at dt 1e-12 vs explicit");
    }
    EXPECT_GT((pair_forces(shear(), q, true, Path::Implicit, dt)[0] -
               pair_forces(shear(), q, false, Path::Implicit, dt)[0])
                  .norm(),
              1e-3 * pair_forces(shear(), q, false, Path::Implicit, dt)[0].norm());
  }
}

TEST(AmbientStrain, AcrossTheLeesEdwardsBoundary) {
  // i near the top, j stored near the bottom: the partner is j's image above, at
  // x_j + offset, y_j + L, moving at u_j + rate L x^.
  const double offset = 3.0, h = 0.08;
  Pair q;
  q.xi = Vec3(6.0, 18.9, 6.0);
  const Vec3 image = q.xi + (q.ai + q.aj + h) * kGeneric.normalized();
  q.xj = image - Vec3(offset, kL, 0.0);
  ASSERT_LT(q.xj.y(), 1.0);
  ASSERT_GT(q.xj.y(), 0.0);
  q.vi = Vec3(0.02, -0.01, 0.005);
  q.vj = Vec3(-0.03, 0.015, -0.01);
  const Vec3 d = image - q.xi, n = d.normalized();
  const Vec3 dv = q.vj + Vec3(kRate * kL, 0, 0) - q.vi;
  const double nEn = kRate * n.x() * n.y();
  for (const bool ambient : {true, false}) {
    const Vec3 want = formula(q, d, dv, ambient ? nEn : 0.0);
    const auto f = pair_forces(shear(), q, ambient, Path::Explicit, 1e-3, offset);
    expect_vec_near(f[0], want, 1e-12, ambient ? "LE ambient" : "LE default");
    EXPECT_EQ((f[0] + f[1]).norm(), 0.0);
    const double dt = 2.45e-3, kinv = inverse_masses(q);
    const auto g = pair_forces(shear(), q, ambient, Path::Implicit, dt, offset);
    expect_vec_near(g[0], want / (1 + zeta_of(q, d) * dt * kinv), 1e-10, "LE implicit");
  }
  // A pair moving with the flow across the boundary feels what the same pair feels inside.
  const auto flow = shear();
  Pair in = q;
  in.xi = Vec3(6.0, 8.0, 6.0);
  in.xj = in.xi + d;
  in.vi = flow->velocity(in.xi);
  in.vj = flow->velocity(in.xj);
  q.vi = flow->velocity(q.xi);
  q.vj = flow->velocity(q.xj);  // its image moves at U(x_j) + rate L = U(image)
  in.wi = in.wj = q.wi = q.wj = flow->rotation(q.xi);
  const Vec3 inside = pair_forces(flow, in, true)[0];
  expect_vec_near(pair_forces(flow, q, true, Path::Explicit, 1e-3, offset)[0], inside, 1e-9,
                  "affine across LE");
  expect_vec_near(inside, zeta_of(q, d) * (q.ai + q.aj) * nEn * n, 1e-10, "affine inside");
}

TEST(AmbientStrain, SinusoidalFlowUsesTheLocalShearRateAtTheMidPoint) {
  const double kappa = 0.08, k = 2 * pi / kL;
  auto flow = std::make_shared<Sinusoidal>(kappa, kL);
  const auto rate_at = [&](double y) { return kappa * k * std::cos(k * y); };
  // Inside the box, and across the periodic boundary in y (mid-point above L).
  for (const double yi : {4.0, 19.6}) {
    Pair q = interior_pair(kGeneric, 0.07);
    q.xi.y() = yi;
    const Vec3 d = (q.ai + q.aj + 0.07) * kGeneric.normalized(), n = d.normalized();
    q.xj = q.xi + d;
    if (q.xj.y() >= kL) q.xj.y() -= kL;  // stored wrapped; no Lees-Edwards in this box
    const double y_mid = yi + 0.5 * d.y();
    const double nEn = rate_at(y_mid) * n.x() * n.y();
    // The test can tell: inside, the rate at either centre differs from the mid-point's;
    // across the boundary, so does the rate half-way between the stored centres.
    const double r_mid = std::abs(rate_at(y_mid));
    if (q.xj.y() > yi) {
      EXPECT_GT(std::abs(rate_at(yi) - rate_at(y_mid)), 0.1 * r_mid);
      EXPECT_GT(std::abs(rate_at(yi + d.y()) - rate_at(y_mid)), 0.1 * r_mid);
    } else {
      EXPECT_GT(std::abs(rate_at(0.5 * (yi + q.xj.y())) - rate_at(y_mid)), 0.1 * r_mid);
    }
    const Vec3 dv = q.vj - q.vi;
    const auto amb = pair_forces(flow, q, true);
    const auto def = pair_forces(flow, q, false);
    expect_vec_near(amb[0], formula(q, d, dv, nEn), 1e-12, "sinusoidal ambient");
    expect_vec_near(def[0], formula(q, d, dv, 0.0), 1e-12, "sinusoidal default");
    EXPECT_EQ((amb[0] + amb[1]).norm(), 0.0);
    const auto imp = pair_forces(flow, q, true, Path::Implicit, 1e-12);
    expect_vec_near(imp[0], amb[0], 1e-7, "sinusoidal implicit at tiny dt");
  }
}
