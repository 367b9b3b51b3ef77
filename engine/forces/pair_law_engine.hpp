// A pair-force engine for any list of pair laws (forces/pair_law.hpp), e.g.
//   using SoftPairs = PairLawEngine<HookeanContactLaw, SoftRepulsion>;  // the registration
//   scene.forces = {std::make_shared<SoftPairs>(HookeanContactLaw{con}, SoftRepulsion{...}),
//                    ...};
// The same two loops as PairForces, for laws that PairForces does not know: the fused,
// vectorised loop (forces/pair_batch_loop.hpp: each law's lane kernel, or its force() in each
// lane) on the steps it handles, the generic loop (forces/pair_loop.hpp) on the others (per-
// particle stress, a law whose with_lane declines). A disengaged law (std::nullopt) is not
// applied. Its neighbour list, with the springs, is the scene's per-pair state, as PairForces'
// (forces/pair_state_owner.hpp), so copies and checkpoints of the scene carry it. No split
// squeeze (PairForces and LubricationSplitting do that); see docs/pair_laws.md.
#pragma once

#include <algorithm>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/engine.hpp"
#include "core/errors.hpp"
#include "core/neighbour_list.hpp"
#include "core/scene.hpp"
#include "forces/pair_batch_loop.hpp"
#include "forces/pair_loop.hpp"
#include "forces/pair_state_owner.hpp"

namespace densus {

template <PairLaw... Laws>
class PairLawEngine final : public Engine {
 public:
  explicit PairLawEngine(std::optional<Laws>... laws, double skin = 0.3)
      : laws_(laws...), state_(NeighbourList(skin, max_reach(laws...))) {
    const bool split = ((laws && pair_loop_detail::lists_squeeze(*laws)) || ...);
    if (split)
      throw InputError("PairLawEngine: a split squeeze needs PairForces and LubricationSplitting");
    batch_.set_applicable(PairBatch::can_apply(laws...));
  }
  std::string name() const override { return "PairLawEngine"; }

  void attach(Scene& scene) override { state_.attach(scene); }

  void apply(Scene& scene) override {
    state_.attach(scene);
    NeighbourList& list = state_.list();
    std::apply(
        [&](const auto&... law) {
          if (fast_path_ && batch_.handles(scene)) {
            batch_.apply(scene, list, buf_, law...);  // (it keeps the list up to date)
            return;
          }
          if (list.needs_rebuild(scene.particles, scene.box))
            list.build(scene.particles, scene.box);
          apply_pair_laws(scene, list, buf_, scene.particle_stress_requested(), law...);
        },
        laws_);
  }

  // The fused loop on the steps it handles (default); off: the generic loop always.
  void set_fast_path(bool on) { fast_path_ = on; }
  bool fast_path() const { return fast_path_; }
  const PairBatch& batch() const { return batch_; }

  // The limits of the engaged laws that have any (add_time_step_limits, see pair_law.hpp).
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override {
    const auto& p = scene.particles;
    if (p.size() == 0) return;
    std::vector<double> radii(p.radius);
    std::sort(radii.begin(), radii.end());
    radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
    std::apply(
        [&](const auto&... law) {
          (
              [&] {
                if constexpr (requires { law->add_time_step_limits(radii, scene.rho(), lim); })
                  if (law) law->add_time_step_limits(radii, scene.rho(), lim);
              }(),
              ...);
        },
        laws_);
  }

  template <class L>
  const std::optional<L>& law() const {
    return std::get<std::optional<L>>(laws_);
  }
  // The scene's list once attached (before: its own, which the first scene takes over).
  NeighbourList& neighbours() { return state_.list(); }
  const NeighbourList& neighbours() const { return state_.list(); }

 private:
  std::tuple<std::optional<Laws>...> laws_;
  PairStateOwner state_;
  PairLoopBuffers buf_;
  PairBatch batch_;
  bool fast_path_ = true;
};

}  // namespace densus
