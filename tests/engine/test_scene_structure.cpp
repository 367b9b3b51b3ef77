// The step's structure: forces, the integrator's pre-observe part, the operations on their
// triggers, the integrator's advance, the updaters; and the split mode that follows the
// integrator.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "core/scene.hpp"
#include "core/trigger.hpp"
#include "helpers.hpp"

namespace densus {
namespace {

// Notes its name in a shared log when it runs.
class Recorder final : public Engine {
 public:
  Recorder(std::string name, std::vector<std::string>& log) : name_(std::move(name)), log_(log) {}
  std::string name() const override { return name_; }
  void apply(Scene&) override { log_.push_back(name_); }

 private:
  std::string name_;
  std::vector<std::string>& log_;
};

class RecordingIntegrator final : public Integrator {
 public:
  explicit RecordingIntegrator(std::vector<std::string>& log)
      : pre_(std::make_shared<Recorder>("pre", log)),
        advance_(std::make_shared<Recorder>("advance", log)) {}
  std::string name() const override { return "RecordingIntegrator"; }
  std::vector<std::shared_ptr<Engine>> pre_observe_steps(const Scene&) const override {
    return {pre_};
  }
  std::vector<std::shared_ptr<Engine>> advance_steps(const Scene&) const override {
    return {advance_};
  }

 private:
  std::shared_ptr<Engine> pre_, advance_;
};

// What an observer sees: the forces and positions of the step.
class Snapshot final : public Engine {
 public:
  std::string name() const override { return "Snapshot"; }
  void apply(Scene& s) override {
    f = s.particles.f;
    x = s.particles.x;
  }
  std::vector<Vec3> f, x;
};

}  // namespace

TEST(Triggers, PeriodicOnAndOr) {
  const PeriodicTrigger every3(3, 1);
  EXPECT_FALSE(every3(0));
  EXPECT_TRUE(every3(1));
  EXPECT_TRUE(every3(4));
  EXPECT_FALSE(every3(5));
  EXPECT_TRUE(PeriodicTrigger()(7));
  const OrTrigger any({std::make_shared<PeriodicTrigger>(10), std::make_shared<OnTrigger>(13)});
  EXPECT_TRUE(any(0));
  EXPECT_TRUE(any(20));
  EXPECT_TRUE(any(13));
  EXPECT_FALSE(any(14));
  EXPECT_THROW(PeriodicTrigger(0), InputError);
  EXPECT_THROW(PeriodicTrigger(2, 2), InputError);
  EXPECT_THROW(OrTrigger({nullptr}), InputError);
}

TEST(SceneStructure, StepRunsForcesPreObserveOperationsAdvanceUpdatersInOrder) {
  std::vector<std::string> log;
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.updaters = {std::make_shared<Recorder>("updater", log)};
  s.add_operation(std::make_shared<Recorder>("op", log), std::make_shared<PeriodicTrigger>(2));
  s.set_integrator(std::make_shared<RecordingIntegrator>(log));
  s.forces = {std::make_shared<Recorder>("force", log)};
  s.set_dt(1e-3);
  s.run(2);
  const std::vector<std::string> want{"force", "pre", "op",      "advance", "updater",
                                      "force", "pre", "advance", "updater"};
  EXPECT_EQ(log, want);
  std::vector<std::string> names;
  for (const auto& e : s.engines()) names.push_back(e->name());
  EXPECT_EQ(names, (std::vector<std::string>{"force", "pre", "op", "advance", "updater"}));
  EXPECT_EQ(s.engine_seconds().size(), 5u);
  EXPECT_TRUE(s.remove_operation(s.operations.at(0).engine));
  EXPECT_FALSE(s.remove_operation(std::make_shared<Recorder>("other", log)));
  EXPECT_THROW(s.add_operation(nullptr), InputError);
}

TEST(SceneStructure, ObserversSeeTheSqueezeImpulsesBeforeTheAdvance) {
  // Two spheres closing in: the split squeeze's impulse / dt is part of the forces an
  // observer sees, and the positions it sees are those of the step, not yet advanced.
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.particles.add(Vec3(12.05, 10, 10), 1.0, 1.0);
  s.particles.v[1] = Vec3(-0.01, 0, 0);
  LubricationParams squeeze;
  squeeze.log_term = false;  // the squeeze term alone
  auto pairs = std::make_shared<PairForces>(squeeze, std::nullopt);
  auto split = std::make_shared<LubricationSplitting>(pairs);
  s.forces = {pairs};
  test::integrate(s, split);
  auto seen = std::make_shared<Snapshot>();
  s.add_operation(seen);
  s.set_dt(1e-3);
  const std::vector<Vec3> x0 = s.particles.x;
  s.run(1);
  ASSERT_EQ(split->impulses().size(), 1u);
  EXPECT_GT(std::abs(split->impulses()[0]), 0.0);
  EXPECT_EQ(seen->x, x0);
  EXPECT_EQ(seen->f, s.particles.f);  // the advance does not change the forces
  const double squeeze_force = std::abs(split->impulses()[0]) / s.dt();
  EXPECT_NEAR(std::abs(seen->f[1].x()), squeeze_force, 1e-12 * squeeze_force);
  EXPECT_NE(s.particles.x[1], x0[1]);
}

TEST(SceneStructure, SplitModeFollowsTheIntegrator) {
  auto sys = test::sheared_packing(100, 0.5, 0.2, 0.01, 1, false, "explicit");
  sys.scene.run(1);
  EXPECT_FALSE(sys.pairs->squeeze_split());
  const double dt_explicit = sys.scene.time_step_limits().chosen();
  test::integrate(sys.scene, std::make_shared<LubricationSplitting>(sys.pairs));
  EXPECT_TRUE(sys.scene.pair_state().squeeze_split().on);
  EXPECT_GT(sys.scene.time_step_limits().chosen(), dt_explicit);
  sys.scene.run(1);
  EXPECT_TRUE(sys.pairs->squeeze_split());
  test::integrate(sys.scene);
  sys.scene.run(1);
  EXPECT_FALSE(sys.pairs->squeeze_split());
  // A copy of the scene keeps the request with the per-pair state.
  test::integrate(sys.scene, std::make_shared<LubricationSplitting>(sys.pairs));
  const Scene copy = sys.scene;
  EXPECT_TRUE(copy.pair_state().squeeze_split().on);
}

}  // namespace densus
