// Rod geometry (SPEC §3.4): union volume, mass and inertia of n_s overlapping spheres on a
// line, computed exactly (core/rod_geometry.hpp), against closed forms where they exist and
// against an independent, seeded Monte Carlo estimate (tolerance: 4 standard errors).
#include <gtest/gtest.h>

#include <random>

#include "core/rigid_bodies.hpp"
#include "core/rod_geometry.hpp"

using namespace densus;

TEST(RodGeometry, PresetsAndValidation) {
  EXPECT_EQ(RodShape::preset(1.5).n_s, 2);
  EXPECT_EQ(RodShape::preset(2.0).n_s, 3);
  EXPECT_EQ(RodShape::preset(3.0).n_s, 5);
  EXPECT_DOUBLE_EQ(RodShape::preset(3.0).aspect_ratio(), 3.0);
  EXPECT_DOUBLE_EQ(RodShape::preset(1.5).spacing, 1.0);
  EXPECT_THROW(RodShape::preset(1.7), InputError);
  EXPECT_THROW((RodShape{3, 1.0, 2.5}.validate()), InputError);  // disconnected
  EXPECT_THROW((RodShape{0, 1.0, 1.0}.validate()), InputError);
  EXPECT_THROW((RodShape{3, -1.0, 1.0}.validate()), InputError);
}

TEST(RodGeometry, ClosedForms) {
  // One sphere.
  const RodProperties s = rod_properties(RodShape{1, 1.3, 1.0}, 2.0);
  const double v1 = 4.0 / 3.0 * pi * std::pow(1.3, 3);
  EXPECT_NEAR(s.volume, v1, 1e-13 * v1);
  EXPECT_NEAR(s.inertia_axial, 0.4 * 2 * v1 * 1.69, 1e-13 * v1);
  EXPECT_NEAR(s.inertia_transverse, 0.4 * 2 * v1 * 1.69, 1e-13 * v1);
  // Two spheres at distance s: 2 V_sphere - lens, lens = pi (4a + s)(2a - s)^2 / 12.
  for (double sp : {0.3, 1.0, 1.7, 2.0}) {
    const RodProperties r = rod_properties(RodShape{2, 1.0, sp}, 1.0);
    const double lens = pi * (4 + sp) * (2 - sp) * (2 - sp) / 12;
    EXPECT_NEAR(r.volume, 2 * 4.0 / 3.0 * pi - lens, 1e-13) << sp;
  }
  // Touching spheres (s = 2a): two solid spheres, parallel axes.
  const RodProperties t = rod_properties(RodShape{3, 1.0, 2.0}, 1.0);
  const double m1 = 4.0 / 3.0 * pi;
  EXPECT_NEAR(t.volume, 3 * m1, 1e-13);
  EXPECT_NEAR(t.inertia_axial, 3 * 0.4 * m1, 1e-13);
  EXPECT_NEAR(t.inertia_transverse, 3 * 0.4 * m1 + 2 * m1 * 4, 1e-12);
  // Spacing a: each extra sphere adds V_sphere - lens(s = a) = 4pi/3 - 5pi/12 = 11 pi/12.
  EXPECT_NEAR(rod_properties(RodShape::preset(3.0), 1.0).volume, 4 * pi / 3 + 4 * 11 * pi / 12,
              1e-13);
}

namespace {
struct McEstimate {
  double value, error;
};
}  // namespace

// Uniform points in the bounding box [-L/2, L/2] x [-a, a]^2; a point is inside when it lies
// within a of some member centre. Estimates volume, axial and transverse moments, first and
// mixed moments (which must vanish), each with its standard error.
TEST(RodGeometry, MatchesMonteCarlo) {
  const RodShape shapes[] = {RodShape::preset(1.5), RodShape::preset(2.0), RodShape::preset(3.0),
                             RodShape{4, 0.8, 1.3}};
  std::mt19937_64 rng(12345);
  const int n = 1000000;
  const double rho = 1.7;
  for (const RodShape& shape : shapes) {
    const RodProperties exact = rod_properties(shape, rho);
    const auto d = shape.member_offsets();
    const double a = shape.radius, half = 0.5 * shape.length();
    std::uniform_real_distribution<double> ux(-half, half), ur(-a, a);
    const double vbox = 2 * half * 4 * a * a;
    // Sums of the sampled quantities and their squares: volume, I_axial, I_trans, x, xy.
    double s[5] = {0, 0, 0, 0, 0}, s2[5] = {0, 0, 0, 0, 0};
    for (int k = 0; k < n; ++k) {
      const Vec3 r(ux(rng), ur(rng), ur(rng));
      bool inside = false;
      for (const Vec3& c : d) inside = inside || (r - c).squaredNorm() < a * a;
      if (!inside) continue;
      const double q[5] = {1, r.y() * r.y() + r.z() * r.z(), r.x() * r.x() + r.z() * r.z(), r.x(),
                           r.x() * r.y()};
      for (int j = 0; j < 5; ++j) {
        s[j] += q[j];
        s2[j] += q[j] * q[j];
      }
    }
    McEstimate mc[5];
    for (int j = 0; j < 5; ++j) {
      const double mean = s[j] / n, var = s2[j] / n - mean * mean;
      mc[j] = {vbox * mean, vbox * std::sqrt(var / n)};
    }
    const double want[5] = {exact.volume, exact.inertia_axial / rho, exact.inertia_transverse / rho,
                            0, 0};
    const char* what[5] = {"volume", "I_axial/rho", "I_transverse/rho", "first moment x",
                           "product xy"};
    for (int j = 0; j < 5; ++j) {
      EXPECT_NEAR(mc[j].value, want[j], 4 * mc[j].error)
          << what[j] << " n_s = " << shape.n_s << " s = " << shape.spacing;
      // The estimate is informative: standard error below 0.2% of the volume scale.
      if (j < 3) {
        EXPECT_LT(mc[j].error, 2e-3 * mc[j].value);
      }
    }
    EXPECT_NEAR(exact.mass, rho * exact.volume, 1e-14 * exact.mass);
  }
}

TEST(RodGeometry, BodyMembersFollowTheBody) {
  Particles p;
  RigidBodies bodies;
  const Box box(20, 20, 20);
  const RodShape shape = RodShape::preset(3.0);
  const Quat q(Eigen::AngleAxisd(0.7, Vec3(0.3, -0.2, 1).normalized()));
  const Index b = bodies.add_rod(p, box, shape, Vec3(19.5, 10, 0.2), q, 1.0);
  ASSERT_EQ(p.size(), 5);
  double msum = 0;
  Vec3 com = Vec3::Zero();
  for (Index i = 0; i < 5; ++i) {
    EXPECT_EQ(p.body[i], b);
    msum += p.mass[i];
    Vec3 u = p.x[i];
    u += (p.image[i].cast<double>().array() * box.edges().array()).matrix();
    com += u / 5;
  }
  EXPECT_NEAR(msum, bodies.mass[b], 1e-12);
  EXPECT_NEAR((com - Vec3(19.5, 10, 0.2)).norm(), 0, 1e-12);  // members wrapped, COM intact
  // Axis along q e_x, members spaced by s.
  Vec3 u0 = p.x[0] + (p.image[0].cast<double>().array() * box.edges().array()).matrix();
  Vec3 u1 = p.x[1] + (p.image[1].cast<double>().array() * box.edges().array()).matrix();
  EXPECT_NEAR(((u1 - u0) - q * Vec3(1, 0, 0)).norm(), 0, 1e-12);
}
