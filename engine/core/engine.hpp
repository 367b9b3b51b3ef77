// An engine is one operation on the scene within a step. The scene's structure (core/scene.hpp:
// force engines, one integrator of sub-steps, operations on triggers, updaters) sets where it
// runs; the engine says what it does.
#pragma once

#include <string>
#include <vector>

#include "core/time_step.hpp"
#include "core/types.hpp"

namespace densus {

class Scene;

// What part of a step an engine is, in the order of the step: forces (add to the force and
// torque arrays), the integrator's sub-steps that need every force of the step first
// (LubricationSplitting), observers that read the step's forces before they are integrated
// (SanityCheck, H5MDWriter), the integration (VelocityVerlet, then RigidBodyIntegrator), and
// changes of the box that follow the step's stress (PressureControl), and what needs the step
// complete (CheckpointWriter, the progress display). A description only: the scene's
// structure, not the stage, decides the order.
enum class Stage { force, force_split, observe, integrate, box, after_step };

class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string name() const = 0;
  virtual Stage stage() const { return Stage::force; }
  virtual void apply(Scene& scene) = 0;
  // Engines that output per-particle stress say so, so the pair loop fills it only then.
  virtual bool wants_particle_stress(const Scene&) const { return false; }
  // An engine that imposes a stress (PressureControl) gives it, so that checks scale the
  // expected velocities with it (SanityCheck); 0: none.
  virtual double imposed_stress() const { return 0.0; }
  // Engines that apply forces add their stability limits.
  virtual void add_time_step_limits(const Scene&, TimeStepLimits&) const {}
  // A pair engine: it fills the scene's per-pair state (neighbour list, springs, squeeze
  // impulses), which is one per scene, so a scene takes one such engine.
  virtual bool holds_pair_state() const { return false; }
  // The engine is about to run on `scene` (Scene::attach_engines): an engine that keeps its
  // state in the scene (PairForces: the per-pair state) makes it its own here.
  virtual void attach(Scene& /*scene*/) {}
  // The scene's particles were reordered (Scene::reorder): the particle that was at index i
  // is now at new_index[i]. Engines that keep per-particle state of their own between steps
  // remap it here (the scene's per-pair state is relabelled by the scene).
  virtual void reorder_particles(const std::vector<Index>& /*new_index*/) {}
};

}  // namespace densus
