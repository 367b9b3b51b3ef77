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
#include "io/checkpoint.hpp"
#include "io/checkpoint_writer.hpp"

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

// Notes the scene's step count when it runs.
class StepRecorder final : public Engine {
 public:
  std::string name() const override { return "StepRecorder"; }
  void apply(Scene& s) override { steps.push_back(s.step()); }
  std::vector<Index> steps;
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

TEST(SceneStructure, AfterStepOperationsRunLastAndSeeTheStepsDone) {
  std::vector<std::string> log;
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  s.updaters = {std::make_shared<Recorder>("updater", log)};
  s.set_integrator(std::make_shared<RecordingIntegrator>(log));
  s.add_after_step(std::make_shared<Recorder>("after", log), std::make_shared<PeriodicTrigger>(2));
  auto steps = std::make_shared<StepRecorder>();
  s.add_after_step(steps, std::make_shared<PeriodicTrigger>(2));
  s.add_operation(std::make_shared<Recorder>("op", log), std::make_shared<PeriodicTrigger>(2));
  s.set_dt(1e-3);
  s.run(3);
  // Observers fire on the step being taken (0, 2), after-step operations on the steps done
  // (2): the observer of step 2 and the after-step operation at 2 done are different steps.
  const std::vector<std::string> want{"pre", "op",      "advance", "updater",
                                      "pre", "advance", "updater", "after",
                                      "pre", "op",      "advance", "updater"};
  EXPECT_EQ(log, want);
  EXPECT_EQ(steps->steps, (std::vector<Index>{2}));
  std::vector<std::string> names;
  for (const auto& e : s.engines()) names.push_back(e->name());
  EXPECT_EQ(names,
            (std::vector<std::string>{"pre", "op", "advance", "updater", "after", "StepRecorder"}));
  EXPECT_EQ(s.engine_seconds().size(), 6u);
  EXPECT_TRUE(s.remove_operation(steps));
  EXPECT_EQ(s.after_step.size(), 1u);
  EXPECT_THROW(s.add_after_step(nullptr), InputError);
  EXPECT_THROW(s.add_after_step(steps, nullptr), InputError);
}

// An after-step operation that removes itself does not disturb the step it runs in.
class RemovesItself final : public Engine {
 public:
  std::string name() const override { return "RemovesItself"; }
  void apply(Scene& s) override {
    ++runs;
    s.remove_operation(self.lock());
  }
  std::weak_ptr<Engine> self;
  int runs = 0;
};

TEST(SceneStructure, AnAfterStepOperationMayRemoveItself) {
  Scene s = test::still_scene(20);
  s.particles.add(Vec3(10, 10, 10), 1.0, 1.0);
  auto once = std::make_shared<RemovesItself>();
  once->self = once;
  auto steps = std::make_shared<StepRecorder>();
  s.add_after_step(once);
  s.add_after_step(steps);
  s.set_dt(1e-3);
  s.run(3);
  EXPECT_EQ(once->runs, 1);
  EXPECT_EQ(steps->steps, (std::vector<Index>{1, 2, 3}));
}

// The checkpoint an after-step CheckpointWriter takes at k steps done is the state an
// uninterrupted run has there: restored into a fresh scene, it continues exactly.
TEST(SceneStructure, CheckpointWriterTakesTheStateBetweenSteps) {
  auto ref = test::sheared_packing(120, 0.56, 0.2, 0.05, 3, true, "implicit");
  ref.scene.run(300);
  auto first = test::sheared_packing(120, 0.56, 0.2, 0.05, 3, true, "implicit");
  const auto fn = test::unique_temp_path("densus_ckpt_writer_test.h5");
  auto writer = std::make_shared<CheckpointWriter>(fn);
  first.scene.add_after_step(writer, std::make_shared<PeriodicTrigger>(100));
  first.scene.run(250);
  EXPECT_EQ(writer->last_step(), 200);
  const Checkpoint c = load_checkpoint(fn);
  EXPECT_EQ(c.step, 200);
  EXPECT_GT(c.pair_i.size(), 0u);
  auto second = test::sheared_packing(120, 0.56, 0.2, 0.05, 3, true, "implicit");
  restore_checkpoint(c, second.scene);
  second.scene.run(100);
  for (Index i = 0; i < ref.scene.particles.size(); ++i) {
    EXPECT_EQ(ref.scene.particles.x[i], second.scene.particles.x[i]);
    EXPECT_EQ(ref.scene.particles.v[i], second.scene.particles.v[i]);
  }
  EXPECT_THROW(CheckpointWriter(""), InputError);
}

// Two pair engines would fill the one per-pair state of the scene in turn, each with its own
// neighbour list and springs: refused, with what to do instead.
TEST(SceneStructure, AScenesPairEngineIsOne) {
  auto sys = test::sheared_packing(60, 0.5, 0.2, 0.01, 1);
  sys.scene.forces.push_back(std::make_shared<PairForces>(LubricationParams{}, std::nullopt));
  try {
    sys.scene.run(1);
    FAIL() << "two pair engines were accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 pair engines (PairForces, PairForces)"),
              std::string::npos)
        << e.what();
  }
  sys.scene.forces.pop_back();
  EXPECT_NO_THROW(sys.scene.run(1));
}

}  // namespace densus
