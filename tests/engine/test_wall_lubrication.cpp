// Sphere-plane lubrication kernel: the Reynolds squeeze 6 pi eta a^2 v / h, the large-radius
// limit of the sphere-sphere kernel, the shear term's signs, the cut-offs.
#include <gtest/gtest.h>

#include <cmath>

#include "forces/lubrication.hpp"
#include "forces/wall_lubrication.hpp"

using namespace densus;

namespace {
// A sphere of radius a above the plane y = 0 (normal +y) at gap h, with velocity v, spin w;
// the plane moves with u.
PlaneGeometry above_plane(double a, double h, const Vec3& v, const Vec3& w, const Vec3& u) {
  PlaneGeometry g = plane_shape(Vec3(0.3, a + h, -0.7), a, Vec3(5, 0, 2), Vec3(0, 1, 0));
  add_plane_velocity(g, u, v, w);
  return g;
}
}  // namespace

TEST(WallLubrication, SqueezeIsReynolds) {
  LubricationParams p;
  p.eta = 1.7;
  p.log_term = false;
  for (double a : {1.0, 1.4, 0.25})
    for (double h_rel : {0.4, 0.1, 0.01, 0.002}) {
      const double h = h_rel * a, v = 0.3;
      WallForce out;
      // the sphere moves down towards the plane at speed v
      ASSERT_TRUE(wall_lubrication_force(
          p, above_plane(a, h, Vec3(0, -v, 0), Vec3::Zero(), Vec3::Zero()), out));
      const double reynolds = 6 * pi * p.eta * a * a * v / h;
      EXPECT_NEAR(out.f.y(), reynolds, 1e-13 * reynolds) << "a " << a << " h " << h;
      EXPECT_EQ(out.f.x(), 0);
      EXPECT_EQ(out.f.z(), 0);
      EXPECT_EQ(out.torque.norm(), 0);
    }
}

TEST(WallLubrication, PlateauCutoffAndEitherSide) {
  LubricationParams p;
  p.log_term = false;
  const double a = 1.2, v = 0.5;
  WallForce at_hc, inside, beyond, below;
  // below h_c a (and in overlap) the force is that of h_c a
  ASSERT_TRUE(wall_lubrication_force(
      p, above_plane(a, p.h_c * a, Vec3(0, -v, 0), Vec3::Zero(), Vec3::Zero()), at_hc));
  ASSERT_TRUE(wall_lubrication_force(
      p, above_plane(a, -0.01 * a, Vec3(0, -v, 0), Vec3::Zero(), Vec3::Zero()), inside));
  EXPECT_NEAR(inside.f.y(), at_hc.f.y(), 1e-10 * at_hc.f.y());  // h_c a read back from x
  EXPECT_NEAR(at_hc.f.y(), 6 * pi * a * a * v / (p.h_c * a), 1e-10 * at_hc.f.y());
  // beyond h_out a: nothing
  EXPECT_FALSE(wall_lubrication_force(
      p, above_plane(a, 1.0001 * p.h_out * a, Vec3(0, -v, 0), Vec3::Zero(), Vec3::Zero()), beyond));
  EXPECT_EQ(beyond.f.norm(), 0);
  EXPECT_TRUE(wall_lubrication_force(
      p, above_plane(a, p.h_out * a, Vec3(0, -v, 0), Vec3::Zero(), Vec3::Zero()), beyond));
  // a sphere below the plane moving up: the mirror image
  PlaneGeometry g = plane_shape(Vec3(0, -a - 0.1, 0), a, Vec3::Zero(), Vec3(0, 1, 0));
  add_plane_velocity(g, Vec3::Zero(), Vec3(0, v, 0), Vec3::Zero());
  ASSERT_TRUE(wall_lubrication_force(p, g, below));
  EXPECT_NEAR(below.f.y(), -6 * pi * a * a * v / 0.1, 1e-12 * 6 * pi * a * a * v / 0.1);
}

// The sphere-sphere kernel with a_j = 1e6 a_i, its surface tangent to the plane at the
// sphere's closest point and moving with the plane (no spin), gives the plane's force.
TEST(WallLubrication, LargeRadiusLimitOfPairKernel) {
  LubricationParams p;
  p.eta = 0.8;
  const double ai = 1.4, aj = 1e6 * ai, h = 0.05 * ai;
  const Vec3 xi(0.2, 3.0, -1.0), vi(0.11, -0.4, 0.07), wi(0.3, -0.2, 0.5), u(0.9, 0.05, -0.3);
  const Vec3 normal = Vec3(0.3, 1.0, -0.2).normalized();
  const Vec3 point = xi - (ai + h) * normal;  // the sphere is on the normal's side
  PlaneGeometry pg = plane_shape(xi, ai, point, normal);
  add_plane_velocity(pg, u, vi, wi);
  WallForce wall;
  ASSERT_TRUE(wall_lubrication_force(p, pg, wall));
  // sphere j: centre aj beyond the plane along -normal, the same gap
  const Vec3 d = -(ai + h + aj) * normal;
  const PairGeometry g = make_pair_geometry(d, d.norm(), u - vi, ai, aj, wi, Vec3::Zero());
  PairForce pair;
  ASSERT_TRUE(lubrication_force(p, g, pair));
  EXPECT_NEAR(pg.h, g.h, 1e-6 * h);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(wall.f[k], pair.f_i[k], 1e-5 * pair.f_i.norm()) << k;
    EXPECT_NEAR(wall.torque[k], pair.torque_i[k], 1e-5 * pair.torque_i.norm()) << k;
  }
  EXPECT_GT(wall.torque.norm(), 0);
}

// Log shear: a sphere at rest under a plane sliding along +x is dragged along +x and turned
// so that its surface near the plane follows the plane (spin about -z for a plane above,
// moving +x: w_z < 0 would carry the top surface along +x).
TEST(WallLubrication, ShearSigns) {
  LubricationParams p;
  const double a = 1.0, h = 0.02, U = 0.4;
  // the plane y = a + h lies above the sphere at the origin
  PlaneGeometry g = plane_shape(Vec3::Zero(), a, Vec3(0, a + h, 0), Vec3(0, 1, 0));
  add_plane_velocity(g, Vec3(U, 0, 0), Vec3::Zero(), Vec3::Zero());
  EXPECT_DOUBLE_EQ(g.n.y(), 1.0);
  WallForce out;
  ASSERT_TRUE(wall_lubrication_force(p, g, out));
  const double c = 6 * pi * a * 8.0 / 15.0 * std::log(a / h);
  EXPECT_NEAR(out.f.x(), c * U, 1e-13 * c * U);
  EXPECT_EQ(out.f.y(), 0);  // no normal motion: no squeeze
  EXPECT_NEAR(out.torque.z(), -a * c * U, 1e-13 * c * U);
  // a sphere rolling with its contact surface moving at the plane's speed feels nothing
  PlaneGeometry roll = plane_shape(Vec3::Zero(), a, Vec3(0, a + h, 0), Vec3(0, 1, 0));
  add_plane_velocity(roll, Vec3(U, 0, 0), Vec3::Zero(), Vec3(0, 0, -U / a));
  WallForce none;
  ASSERT_TRUE(wall_lubrication_force(p, roll, none));
  EXPECT_NEAR(none.f.norm(), 0, 1e-15);
  EXPECT_NEAR(none.torque.norm(), 0, 1e-15);
}

TEST(WallLubrication, ExplicitLimitIsHalfThePairs) {
  LubricationParams p;
  p.log_term = false;
  const double a = 1.0, rho = 1.0;
  const double m = sphere_mass(rho, a);
  const double pair =
      TimeStepConstants::c_lubrication * (m / 2) / squeeze_coefficient(p.eta, a, a, p.h_c * a);
  EXPECT_NEAR(wall_lubrication_time_step(p, a, rho), pair / 2, 1e-15 * pair);
}
