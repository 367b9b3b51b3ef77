// The per-pair state of a scene: the neighbour list of its pair engine, with the contact
// springs and the squeeze impulses it carries from step to step (core/neighbour_list.hpp).
// The scene owns it (Scene::pair_state), so that the scene alone is a complete state: a copy
// of the scene and a checkpoint carry the springs and impulses with the particles. The pair
// engine (PairForces) that uses it is its owner; an engine that attaches to a scene whose
// state is not its own brings its list along (an empty one when it is new).
// It also holds what the scene's integrator asks of the pair engine: whether the squeeze term
// is split off (listed for the integrator's solve instead of applied as a force).
#pragma once

#include <atomic>
#include <cstdint>
#include <utility>

#include "core/neighbour_list.hpp"

namespace densus {

// The integrator's request: split squeeze, and the factor on the contact limit of the time
// step that goes with it (TimeStepConstants::c_contact_implicit).
struct SqueezeSplit {
  bool on = false;
  double contact_dt_factor = 1.0;
  bool operator==(const SqueezeSplit&) const = default;
};

class PairState {
 public:
  PairState() = default;
  PairState(std::uint64_t owner, NeighbourList list) : owner_(owner), list_(std::move(list)) {}

  // Some engine owns the list (a checkpoint stores and restores its pairs only then).
  bool claimed() const { return owner_ != 0; }
  std::uint64_t owner() const { return owner_; }
  NeighbourList& list() { return list_; }
  const NeighbourList& list() const { return list_; }
  const SqueezeSplit& squeeze_split() const { return split_; }
  void set_squeeze_split(const SqueezeSplit& s) { split_ = s; }

  // An owner key that no other call returns (an engine takes one when it is made).
  static std::uint64_t new_owner() {
    static std::atomic<std::uint64_t> last{0};
    return ++last;
  }

 private:
  std::uint64_t owner_ = 0;       // 0: nobody's yet
  NeighbourList list_{1.0, 0.0};  // an empty list until an engine brings its own
  SqueezeSplit split_;            // the integrator's, kept when an engine brings its list
};

}  // namespace densus
