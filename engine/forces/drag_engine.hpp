// Engine applying Stokes drag and torque relative to the scene's streaming flow, to every
// particle that is not a wall particle.
#pragma once

#include "core/engine.hpp"

namespace densus {

class StokesDrag final : public Engine {
 public:
  std::string name() const override { return "StokesDrag"; }
  void apply(Scene& scene) override;
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override;

 private:
  void apply_with_walls(Scene& scene);
};

}  // namespace densus
