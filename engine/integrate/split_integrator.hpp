// The integrator of the scenes: velocity Verlet (kick-drift) for the particles, the rigid-body
// update when the scene has bodies, and optionally the squeeze lubrication split off and
// solved over the step (LubricationSplitting: implicit or Shardlow; none = explicit squeeze).
//   pre-observe: the squeeze solve, whose impulses / dt join the step's forces;
//   advance:     VelocityVerlet (free spheres, the Lees-Edwards images), then
//                RigidBodyIntegrator (it wraps with the images' new offset).
// Attached to a scene, it tells the scene's per-pair state whether the squeeze is split
// (PairForces lists the squeeze pairs instead of applying the squeeze force then).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bodies/rigid_body_integrator.hpp"
#include "core/integrator.hpp"
#include "integrate/lubrication_splitting.hpp"
#include "integrate/velocity_verlet.hpp"

namespace densus {

class SplitIntegrator final : public Integrator {
 public:
  // squeeze: the splitting of the squeeze term (nullptr: explicit, the pair engine applies
  // the squeeze force and velocity Verlet integrates it with the other forces).
  explicit SplitIntegrator(std::shared_ptr<LubricationSplitting> squeeze = nullptr);
  std::string name() const override { return "SplitIntegrator"; }
  std::vector<std::shared_ptr<Engine>> pre_observe_steps(const Scene& scene) const override;
  std::vector<std::shared_ptr<Engine>> advance_steps(const Scene& scene) const override;
  void attach(Scene& scene) override;

  const std::shared_ptr<LubricationSplitting>& squeeze() const { return squeeze_; }
  // What it asks of the pair engine (core/pair_state.hpp).
  SqueezeSplit squeeze_split() const;

 private:
  std::shared_ptr<LubricationSplitting> squeeze_;
  std::shared_ptr<VelocityVerlet> verlet_ = std::make_shared<VelocityVerlet>();
  std::shared_ptr<RigidBodyIntegrator> bodies_ = std::make_shared<RigidBodyIntegrator>();
};

}  // namespace densus
