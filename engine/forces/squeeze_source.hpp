// What a splitting integrator (integrate/lubrication_splitting.hpp) needs of the pair engine
// whose squeeze term it solves: the step's listed squeeze pairs and the lubrication they
// come from. PairLawEngine provides it (forces/pair_law_engine.hpp).
#pragma once

#include <optional>
#include <vector>

#include "forces/lubrication.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

class SqueezeSource {
 public:
  virtual ~SqueezeSource() = default;
  // The lubricated pairs of the last step, in split mode (core/pair_state.hpp's SqueezeSplit).
  virtual const std::vector<SqueezePair>& squeeze_pairs() const = 0;
  // Marks this step's squeeze pairs as integrated (the engine checks it at the next step).
  virtual void take_squeeze_pairs() = 0;
  // The engaged lubrication (none: nothing to split).
  virtual std::optional<LubricationParams> squeeze_lubrication() const = 0;
};

}  // namespace densus
