// Pressure control (integrate/pressure_control.hpp): the affine remap of Scene::set_box_height,
// the loop's relaxation to a target known exactly, a resume that continues bitwise, and rods
// that stay rigid while the box changes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "bodies/rigid_body_integrator.hpp"
#include "helpers.hpp"
#include "integrate/pressure_control.hpp"
#include "io/checkpoint.hpp"
#include "setup/rod_packing.hpp"

using namespace densus;

namespace {

// Columns of touching unit spheres along y, periodic through the box: every sphere presses
// on the one above with k_n delta, delta = 2a - Ly/n. The particle normal stress is then
// -sigma_yy = (columns * n bonds) * d * k_n delta / (Lx Ly Lz) = columns k_n delta / (Lx Lz),
// so the box height that holds a target m is Ly* = n (2a - m Lx Lz / (columns k_n)), and the
// stiffness d ln m / d ln(1/Ly) = d / delta.
struct Columns {
  static constexpr double l = 6.0, k_n = 7000.0;
  static constexpr int n = 5, columns = 4;
  Scene scene;
  std::shared_ptr<PressureControl> control;
  double target_height(double m) const { return n * (2.0 - m * l * l / (columns * k_n)); }
};

Columns columns(double delta0, double target, double tau, double stiffness) {
  const double ly = Columns::n * (2.0 - delta0);
  Columns c{Scene(Box(Columns::l, ly, Columns::l), std::make_shared<SimpleShear>(0.0, ly)),
            nullptr};
  for (double x : {1.5, 4.5})
    for (double z : {1.5, 4.5})
      for (int k = 0; k < Columns::n; ++k)
        c.scene.particles.add(Vec3(x, (k + 0.5) * ly / Columns::n, z), 1.0, 1.0, 0);
  ContactParams con;
  con.mu_p = 0.0;
  auto pairs = std::make_shared<PairForces>(std::nullopt, con, 0.3);
  c.control = std::make_shared<PressureControl>(target, tau, stiffness);
  c.scene.forces = {pairs, std::make_shared<StokesDrag>()};
  test::integrate(c.scene);
  c.scene.updaters = {c.control};
  c.scene.choose_time_step();
  return c;
}

double run_for(Scene& s, double time) {
  s.run(static_cast<Index>(std::lround(time / s.dt())));
  return s.box.edges().y();
}

}  // namespace

// The remap is affine: every position scales with Ly, the velocities keep their difference
// from the streaming flow, the flow and the Lees-Edwards velocity follow the new height, and
// every pair separation (across the sheared boundary too) scales in y only.
TEST(PressureControl, BoxHeightChangeIsAffine) {
  auto sys = test::sheared_packing(120, 0.5, 0.2, 0.02, 3);
  Scene& s = sys.scene;
  s.run(300);
  const Scene before = s;
  const double ly = s.box.edges().y(), f = 1.013;
  s.set_box_height(ly * f);
  EXPECT_DOUBLE_EQ(s.box.edges().y(), ly * f);
  EXPECT_DOUBLE_EQ(s.box.le_velocity(), 0.02 * ly * f);
  EXPECT_DOUBLE_EQ(s.flow().lees_edwards_velocity(), 0.02 * ly * f);
  const Index n = s.particles.size();
  for (Index i = 0; i < n; ++i) {
    const Vec3 &x0 = before.particles.x[i], &x1 = s.particles.x[i];
    EXPECT_NEAR(x1.y(), x0.y() * f, 1e-12);
    EXPECT_EQ(x1.x(), x0.x());
    EXPECT_EQ(x1.z(), x0.z());
    // (A copy of the scene shares its flow, so the old streaming velocity is written out.)
    const double peculiar0 = before.particles.v[i].x() - 0.02 * (x0.y() - 0.5 * ly);
    EXPECT_NEAR(s.particles.v[i].x() - s.flow().ux(x1.y()), peculiar0, 1e-12);
  }
  int across = 0;
  for (Index i = 0; i < n; ++i)
    for (Index j = i + 1; j < n; ++j) {
      Vec3 d0 = before.particles.x[j] - before.particles.x[i];
      const int ky = before.box.minimum_image(d0);
      if (d0.norm() > 4.0) continue;
      Vec3 d1 = s.particles.x[j] - s.particles.x[i];
      s.box.minimum_image(d1);
      EXPECT_NEAR(d1.x(), d0.x(), 1e-9);
      EXPECT_NEAR(d1.y(), d0.y() * f, 1e-9);
      EXPECT_NEAR(d1.z(), d0.z(), 1e-9);
      across += ky != 0;
    }
  EXPECT_GT(across, 0);  // pairs across the Lees-Edwards boundary were checked
}

TEST(PressureControl, FlowInAFixedBoxRefusesAHeightChange) {
  Scene s(Box(10, 10, 10), std::make_shared<Sinusoidal>(0.1, 10.0));
  s.particles.add(Vec3(5, 5, 5), 1.0, 1.0, 0);
  EXPECT_THROW(s.set_box_height(11.0), InputError);
  EXPECT_EQ(s.box.edges().y(), 10.0);
  EXPECT_EQ(s.particles.x[0].y(), 5.0);  // nothing moved
}

// From above and from below, the box height goes to the one that holds the target exactly,
// without overshoot, at the rate 1/tau that the loop is built for when its stiffness is
// the system's.
TEST(PressureControl, ColumnsRelaxToTheHeightThatHoldsTheTarget) {
  const double target = 0.05 * Columns::columns * Columns::k_n / (Columns::l * Columns::l);
  const double tau = 2.0;
  for (double delta0 : {0.1, 0.02}) {
    SCOPED_TRACE("initial overlap " + std::to_string(delta0));
    const double stiffness = (2.0 - 0.05) / 0.05;
    Columns c = columns(delta0, target, tau, stiffness);
    const double goal = c.target_height(target);
    const double start = c.scene.box.edges().y() - goal;
    double e1 = 0, e2 = 0;
    for (int k = 1; k <= 12; ++k) {
      const double e = run_for(c.scene, tau) - goal;
      EXPECT_GT(e * start, 0) << "overshoot after " << k * tau << " time units";
      if (k == 2) e1 = e;
      if (k == 3) e2 = e;
    }
    // One relaxation time between samples: the error falls by about e.
    EXPECT_NEAR(std::log(e1 / e2), 1.0, 0.3);
    EXPECT_NEAR(c.scene.box.edges().y(), goal, 1e-4 * goal);
    c.scene.run(1);
    EXPECT_NEAR(c.control->measured(c.scene), target, 1e-3 * target);
  }
}

// A loop with the wrong sign runs away from the target instead: the test above would catch it.
TEST(PressureControl, ColumnsWithoutControlKeepTheirHeight) {
  Columns c = columns(0.1, 1.0, 2.0, 39.0);
  c.scene.updaters.pop_back();
  const double ly = c.scene.box.edges().y();
  run_for(c.scene, 10.0);
  EXPECT_EQ(c.scene.box.edges().y(), ly);
}

TEST(PressureControl, BadSettingsAreRejectedWithTheirName) {
  auto message = [](auto f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message([] { PressureControl(-1, 1, 1); }).find("target pressure"), std::string::npos);
  EXPECT_NE(message([] { PressureControl(1, 0, 1); }).find("relaxation time"), std::string::npos);
  EXPECT_NE(message([] { PressureControl(1, 1, NAN); }).find("stiffness"), std::string::npos);
  EXPECT_NE(message([] { PressureControl::stiffness_at(0); }).find("viscous number"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(PressureControl::stiffness_at(0.01), 22.0);
}

// A sheared suspension under pressure control: a run restored from a checkpoint continues
// bitwise (the box height travels in the checkpoint), and the box did change.
TEST(PressureControl, CheckpointRestoreContinuesBitwise) {
  auto make = [] {
    auto sys = test::sheared_packing(150, 0.55, 0.2, 0.02, 5, true, "implicit");
    sys.scene.updaters.push_back(
        std::make_shared<PressureControl>(2.0, 0.5 / 0.02, PressureControl::stiffness_at(0.01)));
    return sys;
  };
  auto ref = make();
  const double ly0 = ref.scene.box.edges().y();
  ref.scene.run(3000);
  EXPECT_GT(std::abs(ref.scene.box.edges().y() - ly0), 1e-3 * ly0);
  auto first = make();
  first.scene.run(1500);
  const auto fn = test::unique_temp_path("densus_pressure_ckpt.h5");
  save_checkpoint(first.scene, fn);
  auto second = make();
  restore_checkpoint(second.scene, fn);
  std::filesystem::remove(fn);
  EXPECT_EQ(second.scene.box.edges().y(), first.scene.box.edges().y());
  EXPECT_EQ(second.scene.box.le_velocity(), first.scene.box.le_velocity());
  second.scene.run(1500);
  EXPECT_EQ(second.scene.box.edges().y(), ref.scene.box.edges().y());
  for (Index i = 0; i < ref.scene.particles.size(); ++i) {
    EXPECT_EQ(ref.scene.particles.x[i], second.scene.particles.x[i]);
    EXPECT_EQ(ref.scene.particles.v[i], second.scene.particles.v[i]);
  }
}

// Rods under pressure control: the centres follow the box, the members stay at their
// body-frame offsets (rigid), through a compression of several %.
TEST(PressureControl, RodsStayRigidWhileTheBoxChanges) {
  RodPackingParams rp;
  rp.phi = 0.45;
  rp.seed = 2;
  const Box box = box_for_rods(40, rp, Vec3(1, 1, 1));
  const RodPacking pk = rod_packing(box, 40, rp);
  Scene s(pk.box, std::make_shared<SimpleShear>(0.02, pk.box.edges().y()));
  add_to_scene(pk, s);
  ContactParams con;
  con.mu_p = 0.0;
  LubricationParams lub;
  auto pairs = std::make_shared<PairForces>(lub, con, 0.3);
  // A target far above the suspension's stress: the box shrinks at the loop's top rate.
  s.forces = {pairs, std::make_shared<StokesDrag>()};
  test::integrate(
      s, std::make_shared<LubricationSplitting>(pairs, LubricationSplitting::Scheme::Implicit));
  s.updaters = {std::make_shared<PressureControl>(50.0, 2.0, 1.0)};
  s.choose_time_step();
  const double ly0 = s.box.edges().y();
  s.run(4000);
  EXPECT_LT(s.box.edges().y(), 0.97 * ly0);
  const RigidBodies& B = s.bodies;
  for (Index b = 0; b < B.size(); ++b) {
    const Eigen::Matrix3d Q = B.rotation(b);
    for (Index k = 0; k < B.count[b]; ++k) {
      Vec3 d = s.particles.x[B.first[b] + k] - B.x[b];
      s.box.minimum_image(d);
      EXPECT_NEAR((d - Q * B.offset[B.first_offset[b] + k]).norm(), 0.0, 1e-9);
    }
  }
}
