// The state of the current step as a snapshot records it: the integrator keeps half-step
// velocities (integrate/velocity_verlet.hpp), so the full-step ones are formed from the
// step's forces. Shared by the writer and the in-run profile sampler, so that both see the
// same velocities.
#pragma once

#include <vector>

#include "core/types.hpp"

namespace densus {

class Scene;

struct FullStepState {
  std::vector<Vec3> v;       // per particle (scene order); rod members move rigidly
  std::vector<Vec3> body_v;  // per rigid body: centre-of-mass velocity
  std::vector<Vec3> body_w;  // per rigid body: angular velocity
  // Fills the three from the scene's current step.
  void compute(const Scene& scene);
};

}  // namespace densus
