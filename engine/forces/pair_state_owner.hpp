// A pair engine's hold on the per-pair state (core/pair_state.hpp): a list of its own until it
// attaches to a scene, the scene's from then on. A scene whose state is another engine's (or
// nobody's) takes the engine's list with its springs, as the engine's own list went with it
// before the scene held it; a copy of a scene the engine ran on keeps its own. The request of
// the scene's integrator (SqueezeSplit) stays the scene's.
#pragma once

#include <cstdint>
#include <memory>
#include <utility>

#include "core/neighbour_list.hpp"
#include "core/pair_state.hpp"
#include "core/scene.hpp"

namespace densus {

class PairStateOwner {
 public:
  explicit PairStateOwner(NeighbourList own)
      : state_(std::make_shared<PairState>(key_, std::move(own))) {}
  void attach(Scene& scene) {
    if (state_.get() == &scene.pair_state()) return;
    if (scene.pair_state().owner() != key_) {
      const SqueezeSplit split = scene.pair_state().squeeze_split();
      scene.pair_state() = *state_;
      scene.pair_state().set_squeeze_split(split);
    }
    state_ = scene.pair_state_ptr();
  }
  NeighbourList& list() { return state_->list(); }
  const NeighbourList& list() const { return state_->list(); }

 private:
  std::uint64_t key_ = PairState::new_owner();
  std::shared_ptr<PairState> state_;
};

}  // namespace densus
