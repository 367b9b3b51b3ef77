// The scene's integrator: one object that owns the sub-steps which turn a step's forces into
// the next state. It has two parts, so that the observers (writers, checks) see the step's
// forces complete but the state not yet advanced:
//   pre-observe: sub-steps that need every force of the step and add to them (the squeeze
//                solve of a split integrator, whose impulses / dt become forces);
//   advance:     the updates of velocities and positions (particles, rigid bodies).
// Each sub-step is an Engine, so the scene attaches, times, reorders and asks them for their
// stability limits as it does its other engines; the integrator only says which and in what
// order. Concrete integrators: integrate/split_integrator.hpp.
#pragma once

#include <memory>
#include <vector>

#include "core/engine.hpp"

namespace densus {

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  // The sub-steps of each part, in order; `scene` tells which apply (bodies or none).
  virtual std::vector<std::shared_ptr<Engine>> pre_observe_steps(const Scene& scene) const = 0;
  virtual std::vector<std::shared_ptr<Engine>> advance_steps(const Scene& scene) const = 0;
  // Tells the scene's per-pair state what the integrator needs of the pair engine (a split
  // squeeze: core/pair_state.hpp); called when it is set on the scene and before each step.
  virtual void attach(Scene& /*scene*/) {}
};

}  // namespace densus
