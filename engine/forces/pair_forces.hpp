// The pair-force engine: applies the enabled built-in pair laws to every pair of the scene's
// neighbour list (Scene::pair_state, which it owns; the list reaches as far as its laws and
// carries the contact history and the squeeze impulses) through the generic pair loop
// (forces/pair_loop.hpp), and adds the stress sums.
//
// Pair-law registry. A pair law is a kernel plus its traits (forces/pair_law.hpp: reach,
// velocity need, history, stress part), and both loops, the fused vectorised one
// (forces/pair_batch_loop.hpp) and the generic one (forces/pair_loop.hpp), are instantiated
// for a compile-time list of laws (no run-time dispatch per pair, no law-specific code in
// either loop). The built-in laws are registered in one line, PairForces::laws() (their order
// is the order in which their forces are summed). A new law is a kernel type and one entry in
// such a list: `PairLawEngine<HookeanContactLaw, MyLaw>` (forces/pair_law_engine.hpp), fast
// path included, or here (with its parameters and a binding).
// Details: docs/pair_laws.md; an example: tests/engine/test_pair_laws.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <tuple>
#include <vector>

#include "core/engine.hpp"
#include "core/neighbour_list.hpp"
#include "core/pair_state.hpp"
#include "forces/hookean_contact.hpp"
#include "forces/lubrication.hpp"
#include "forces/pair_batch.hpp"
#include "forces/pair_loop.hpp"
#include "forces/pair_state_owner.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

class PairForces final : public Engine {
 public:
  PairForces(std::optional<LubricationParams> lubrication, std::optional<ContactParams> contact,
             double skin = 0.3);
  std::string name() const override { return "PairForces"; }
  void apply(Scene& scene) override;
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override;
  // Makes the scene's per-pair state its own (core/pair_state.hpp).
  void attach(Scene& scene) override;

  const std::optional<LubricationParams>& lubrication() const { return lub_; }
  const std::optional<ContactParams>& contact() const { return contact_; }
  // The neighbour list of the scene it last ran on or was attached to; before that, one of its
  // own (empty until filled), which the first scene it attaches to takes over.
  NeighbourList& neighbours() { return state_.list(); }
  const NeighbourList& neighbours() const { return state_.list(); }
  // Attaches to the scene and brings its list up to date.
  void update_neighbours(Scene& scene);

  // Split squeeze: the loop does not apply the squeeze term but lists the lubricated pairs
  // (squeeze_pairs()) for a splitting integrator, which must run later in the same step and
  // call take_squeeze_pairs(). Asked for by the scene's integrator through the scene's
  // per-pair state (SqueezeSplit, core/pair_state.hpp), which the engine follows when it
  // attaches and at each step; off = explicit squeeze force. Its contact_dt_factor scales the
  // contact limit of the time step in split mode (TimeStepConstants::c_contact_implicit).
  bool squeeze_split() const { return split_.on; }
  const std::vector<SqueezePair>& squeeze_pairs() const { return buf_.squeeze_pairs; }
  // Marks this step's squeeze pairs as integrated (checked at the next step).
  void take_squeeze_pairs() { squeeze_taken_ = true; }

  // The fused loop over active pairs (forces/pair_batch.hpp) computes the steps it handles;
  // off = the generic loop always (same results to rounding; for tests and
  // benchmarks).
  void set_fast_path(bool on) { fast_path_ = on; }
  bool fast_path() const { return fast_path_; }
  const PairBatch& batch() const { return batch_; }

  // The built-in laws as the loop applies them (disengaged when their parameters are unset).
  std::optional<LubricationLaw> lubrication_law() const;
  std::optional<HookeanContactLaw> contact_law() const;
  // The registry: the laws both loops apply, each when engaged, their forces summed in this
  // order (the fused loop for this list is instantiated in pair_batch.cpp).
  std::tuple<std::optional<LubricationLaw>, std::optional<HookeanContactLaw>> laws() const {
    return laws_for(split_);
  }

 private:
  std::tuple<std::optional<LubricationLaw>, std::optional<HookeanContactLaw>> laws_for(
      const SqueezeSplit& split) const;
  void laws_changed();                    // tells the fused loop whether it applies them
  void follow_split(const Scene& scene);  // takes the scene's SqueezeSplit
  std::optional<LubricationParams> lub_;
  std::optional<ContactParams> contact_;
  PairStateOwner state_;  // the scene's per-pair state once attached
  PairLoopBuffers buf_;   // per-range buffers and the squeeze pairs
  SqueezeSplit split_;
  bool squeeze_taken_ = true;
  PairBatch batch_;
  bool fast_path_ = true;
};

}  // namespace densus
