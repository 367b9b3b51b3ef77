// Writes the scene's checkpoint (io/checkpoint.hpp) as an after-step operation of the scene,
// so that the schedule of checkpoints is the scene's, like every other output's, and a
// checkpoint is always taken between two complete steps.
#pragma once

#include <string>

#include "core/engine.hpp"

namespace densus {

class CheckpointWriter final : public Engine {
 public:
  explicit CheckpointWriter(std::string filename);
  std::string name() const override { return "CheckpointWriter"; }
  Stage stage() const override { return Stage::after_step; }
  void apply(Scene& scene) override;
  const std::string& filename() const { return filename_; }
  // Scene::step() of its last checkpoint (-1: none yet).
  Index last_step() const { return last_step_; }

 private:
  std::string filename_;
  Index last_step_ = -1;
};

}  // namespace densus
