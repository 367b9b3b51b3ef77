// Lees-Edwards boundaries: separations and relative velocities across the sheared boundary.
#include <gtest/gtest.h>

#include "helpers.hpp"

using namespace densus;

TEST(LeesEdwards, MinimumImageAndVelocityAcrossBoundary) {
  Box box(10, 20, 10);
  const double rate = 0.1;
  box.set_le_velocity(rate * 20);  // image above moves at +2 in x
  box.set_le_offset(3.0);          // and sits 3 to the right
  // i near the top, j near the bottom: j's image above is at (x_j + 3, y_j + 20).
  const Vec3 ri(5.0, 19.5, 5.0), rj(2.5, 0.7, 5.2);
  Vec3 d = rj - ri;
  const int ky = box.minimum_image(d);
  EXPECT_EQ(ky, -1);  // j's image used lies one box above (ky = -1 box "below")
  EXPECT_NEAR(d.x(), (2.5 + 3.0) - 5.0, 1e-12);
  EXPECT_NEAR(d.y(), (0.7 + 20) - 19.5, 1e-12);
  EXPECT_NEAR(d.z(), 0.2, 1e-12);
  Vec3 dv(0.0, 0.0, 0.0);  // both at rest in the lab frame
  box.image_velocity(dv, ky);
  EXPECT_NEAR(dv.x(), 2.0, 1e-12);  // the image above moves with +rate * Ly
  // Offsets wrap modulo Lx but unwrapped offset keeps growing.
  box.set_le_offset(23.0);
  EXPECT_NEAR(box.le_offset(), 3.0, 1e-12);
  EXPECT_NEAR(box.unwrapped_offset(), 23.0, 1e-12);
}

TEST(LeesEdwards, WrapShiftsPositionAndVelocity) {
  Box box(10, 20, 10);
  box.set_le_velocity(2.0);
  box.set_le_offset(3.0);
  Vec3 r(1.0, 20.5, 4.0), v(0.9, 0, 0);
  Vec3i img = Vec3i::Zero();
  box.wrap(r, v, img);  // leaves through the top: enters at the bottom, shifted back by 3
  EXPECT_NEAR(r.y(), 0.5, 1e-12);
  EXPECT_NEAR(r.x(), 8.0, 1e-12);  // 1 - 3 + 10
  EXPECT_NEAR(v.x(), 0.9 - 2.0, 1e-12);
  EXPECT_EQ(img.y(), 1);
  EXPECT_EQ(img.x(), -1);
}

TEST(LeesEdwards, PairAcrossBoundaryFeelsSameForceAsUnwrappedPair) {
  const double rate = 0.2, ly = 20;
  auto make = [&](const Vec3& xj, const Vec3& vj, double offset) {
    Scene s(Box(12, ly, 12), std::make_shared<SimpleShear>(rate, ly));
    s.box.set_le_offset(offset);
    s.particles.add(Vec3(6, 19.4, 6), 1.0, 1.0);
    s.particles.add(xj, 1.4, 1.0);
    s.particles.v[1] = vj;
    auto pairs = std::make_shared<PairForces>(LubricationParams{}, ContactParams{7000, 7000, 0.3});
    s.forces = {pairs};
    s.set_dt(1e-4);
    s.run(1);
    return std::pair{s.particles.f[0], s.particles.t[0]};
  };
  // Reference: j placed just above i inside a tall box region (no boundary between them).
  // Across the boundary: j stored near y = 0 at x shifted back by the offset, moving with
  // the lab velocity that its image minus rate*Ly has.
  const double offset = 4.0;
  const Vec3 dj(0.3, 2.38, -0.2);  // separation from i (overlapping: contact + lubrication)
  const Vec3 vrel(0.05, -0.02, 0.01);
  // Reference in a box with Ly' = 40 where no boundary intervenes and no offset applies.
  Scene ref(Box(12, 40, 12), std::make_shared<SimpleShear>(rate, 40));
  ref.particles.add(Vec3(6, 19.4, 6), 1.0, 1.0);
  ref.particles.add(Vec3(6, 19.4, 6) + dj, 1.4, 1.0);
  ref.particles.v[1] = vrel;
  auto pr = std::make_shared<PairForces>(LubricationParams{}, ContactParams{7000, 7000, 0.3});
  ref.forces = {pr};
  ref.set_dt(1e-4);
  ref.run(1);
  Vec3 xj = Vec3(6, 19.4, 6) + dj;
  xj.y() -= ly;
  xj.x() -= offset;
  const auto [f, t] = make(xj, vrel - Vec3(rate * ly, 0, 0), offset);
  EXPECT_GT(ref.particles.f[0].norm(), 1.0);
  EXPECT_NEAR((f - ref.particles.f[0]).norm(), 0, 1e-9 * ref.particles.f[0].norm());
  EXPECT_NEAR((t - ref.particles.t[0]).norm(), 0, 1e-9 * ref.particles.t[0].norm());
}
