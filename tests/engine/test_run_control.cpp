// Same seed -> same trajectory; checkpoint + restore reproduces an uninterrupted run;
// bad input fails with a clear message.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "helpers.hpp"
#include "io/checkpoint.hpp"

using namespace densus;

TEST(RunControl, SameSeedSameTrajectory) {
  auto a = test::sheared_packing(150, 0.55, 0.2, 0.02, 9);
  auto b = test::sheared_packing(150, 0.55, 0.2, 0.02, 9);
  a.scene.run(3000);
  b.scene.run(3000);
  for (Index i = 0; i < a.scene.particles.size(); ++i) {
    EXPECT_EQ(a.scene.particles.x[i], b.scene.particles.x[i]);
    EXPECT_EQ(a.scene.particles.v[i], b.scene.particles.v[i]);
  }
}

TEST(RunControl, CheckpointRestoreContinuesExactly) {
  auto ref = test::sheared_packing(150, 0.58, 0.3, 0.05, 4);
  ref.scene.run(4000);
  auto first = test::sheared_packing(150, 0.58, 0.3, 0.05, 4);
  first.scene.run(2000);
  const auto fn = test::unique_temp_path("densus_ckpt_test.h5");
  save_checkpoint(capture_checkpoint(first.scene, first.pairs.get()), fn);
  const Checkpoint loaded = load_checkpoint(fn);
  EXPECT_GT(loaded.pair_i.size(), 0u);  // springs of touching pairs are saved
  auto second = test::sheared_packing(150, 0.58, 0.3, 0.05, 4);
  restore_checkpoint(loaded, second.scene, second.pairs.get());
  EXPECT_EQ(second.scene.step(), 2000);
  second.scene.run(2000);
  for (Index i = 0; i < ref.scene.particles.size(); ++i) {
    EXPECT_NEAR((ref.scene.particles.x[i] - second.scene.particles.x[i]).norm(), 0, 1e-9);
    EXPECT_NEAR((ref.scene.particles.v[i] - second.scene.particles.v[i]).norm(), 0, 1e-9);
  }
}

// The scene alone is the whole state: its checkpoint holds the springs and impulses that the
// form with the pair engine held, and restoring it needs no pair engine beside the scene.
TEST(RunControl, CheckpointNeedsOnlyTheScene) {
  auto first = test::sheared_packing(150, 0.58, 0.3, 0.05, 4, true, "implicit");
  first.scene.run(500);
  const Checkpoint old_form = capture_checkpoint(first.scene, first.pairs.get());
  const Checkpoint c = capture_checkpoint(first.scene);
  ASSERT_GT(c.pair_i.size(), 0u);
  EXPECT_EQ(c.pair_i, old_form.pair_i);
  EXPECT_EQ(c.pair_j, old_form.pair_j);
  EXPECT_EQ(c.pair_xi, old_form.pair_xi);
  EXPECT_EQ(c.pair_impulse, old_form.pair_impulse);
  EXPECT_EQ(c.pair_impulse_before, old_form.pair_impulse_before);
  EXPECT_TRUE(capture_checkpoint(first.scene, nullptr).pair_i.empty());
  const auto fn = test::unique_temp_path("densus_ckpt_scene_test.h5");
  save_checkpoint(first.scene, fn);
  auto a = test::sheared_packing(150, 0.58, 0.3, 0.05, 4, true, "implicit");
  auto b = test::sheared_packing(150, 0.58, 0.3, 0.05, 4, true, "implicit");
  restore_checkpoint(a.scene, fn);
  restore_checkpoint(load_checkpoint(fn), b.scene, b.pairs.get());
  std::filesystem::remove(fn);
  EXPECT_EQ(a.pairs->neighbours().pair_impulse(), b.pairs->neighbours().pair_impulse());
  a.scene.run(200);
  b.scene.run(200);
  for (Index i = 0; i < a.scene.particles.size(); ++i) {
    EXPECT_EQ(a.scene.particles.x[i], b.scene.particles.x[i]);
    EXPECT_EQ(a.scene.particles.v[i], b.scene.particles.v[i]);
  }
}

// A copy of a scene has its own per-pair state: running the copy leaves the springs of the
// original as they were.
TEST(RunControl, SceneCopyHasItsOwnPairState) {
  auto sys = test::sheared_packing(150, 0.58, 0.3, 0.05, 4);
  sys.scene.run(2000);
  const std::vector<Vec3> springs = sys.scene.pair_state().list().pair_state();
  ASSERT_TRUE(std::any_of(springs.begin(), springs.end(),
                          [](const Vec3& xi) { return xi.squaredNorm() > 0; }));
  Scene copy = sys.scene;
  copy.run(50);
  EXPECT_EQ(sys.scene.pair_state().list().pair_state(), springs);
  EXPECT_NE(copy.pair_state().list().pair_state(), springs);
}

TEST(RunControl, BadInputIsRejectedWithItsName) {
  auto expect_message = [](auto&& fn, const std::string& needle) {
    try {
      fn();
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_message([] { Box(0, 1, 1); }, "box Lx");
  expect_message([] { Box(1, -2, 1); }, "box Ly");
  expect_message([] { SimpleShear(std::nan(""), 10); }, "shear_rate");
  expect_message(
      [] {
        Particles p;
        p.add(Vec3(1, 1, 1), -1.0, 1.0);
      },
      "radius");
  expect_message(
      [] {
        Particles p;
        p.add(Vec3(1, 1, 1), 0.0, 1.0);
      },
      "radius");
  expect_message(
      [] {
        Particles p;
        p.add(Vec3(INFINITY, 1, 1), 1.0, 1.0);
      },
      "position");
  expect_message(
      [] {
        ContactParams c{7000, 7000, -0.1};
        c.validate();
      },
      "mu_p");
  expect_message(
      [] {
        LubricationParams l{1, 0.6, 0.5, true};
        l.validate();
      },
      "h_c");
  expect_message([] { Scene(Box(10, 10, 10), nullptr); }, "flow");
  expect_message(
      [] {
        auto sys = test::sheared_packing(50, 0.4, 0.1, 0.01, 1);
        sys.scene.run(0);
      },
      "steps");
  expect_message(
      [] {
        auto sys = test::sheared_packing(50, 0.4, 0.1, 0.01, 1);
        sys.scene.set_dt(-1);
      },
      "dt");
}
