#include "io/checkpoint_writer.hpp"

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "io/checkpoint.hpp"

namespace densus {

CheckpointWriter::CheckpointWriter(std::string filename) : filename_(std::move(filename)) {
  if (filename_.empty()) throw InputError("CheckpointWriter: the file name must not be empty");
}

void CheckpointWriter::apply(Scene& scene) {
  save_checkpoint(scene, filename_);
  last_step_ = scene.step();
}

}  // namespace densus
