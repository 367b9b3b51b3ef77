// The pair-force engine for a list of pair laws (forces/pair_law.hpp). The list is the
// registration, one line:
//   using SoftPairs = PairLawEngine<HookeanContactLaw, SoftRepulsion>;
//   scene.forces = {std::make_shared<SoftPairs>(HookeanContactLaw{con}, SoftRepulsion{...}),
//                   ...};
// PairForces, the engine of the Python scenes, is this engine for the built-in laws
// (forces/pair_forces.hpp). Both loops run on the list: the fused, vectorised one
// (forces/pair_batch_loop.hpp: each law's lane kernel, or its force() in each lane) on the
// steps it handles, the generic one (forces/pair_loop.hpp) on the others (per-particle stress,
// a law whose with_lane declines). A disengaged law (std::nullopt) is not applied. The
// neighbour list, with the springs and squeeze impulses, is the scene's per-pair state
// (forces/pair_state_owner.hpp). The laws follow the scene's SqueezeSplit (a law's follow()):
// split, the lubrication lists its pairs for the integrator's LubricationSplitting instead of
// applying the squeeze force. See docs/pair_laws.md.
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
#include "forces/lubrication.hpp"
#include "forces/pair_batch_loop.hpp"
#include "forces/pair_loop.hpp"
#include "forces/pair_state_owner.hpp"
#include "forces/squeeze_source.hpp"

namespace densus {

template <PairLaw... Laws>
class PairLawEngine : public Engine, public SqueezeSource {
 public:
  // The split comes from the scene's integrator, not from a law made in split mode.
  explicit PairLawEngine(std::optional<Laws>... laws, double skin = 0.3)
      : laws_(laws...), state_(NeighbourList(skin, max_reach(laws...))) {
    const bool split = ((laws && pair_loop_detail::lists_squeeze(*laws)) || ...);
    if (split)
      throw InputError(
          "PairLawEngine: the squeeze is split by the scene's integrator (SplitIntegrator with a "
          "LubricationSplitting), not by a law made in split mode");
    batch_.set_applicable(PairBatch::can_apply(laws...));
  }
  std::string name() const override { return "PairLawEngine"; }
  bool holds_pair_state() const override { return true; }

  // Makes the scene's per-pair state its own and follows its SqueezeSplit.
  void attach(Scene& scene) override;

  void apply(Scene& scene) override;

  // The fused loop on the steps it handles (default); off: the generic loop always.
  void set_fast_path(bool on) { fast_path_ = on; }
  bool fast_path() const { return fast_path_; }
  const PairBatch& batch() const { return batch_; }

  // The limits of the engaged laws that have any (add_time_step_limits, see pair_law.hpp), as
  // they are under the scene's SqueezeSplit.
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override;

  // The laws as the loops apply them (a disengaged one is std::nullopt), in summation order.
  const std::tuple<std::optional<Laws>...>& laws() const { return laws_; }
  template <class L>
  const std::optional<L>& law() const {
    return std::get<std::optional<L>>(laws_);
  }
  // The neighbour list of the scene it last ran on or was attached to; before that, one of its
  // own (empty until filled), which the first scene it attaches to takes over.
  NeighbourList& neighbours() { return state_.list(); }
  const NeighbourList& neighbours() const { return state_.list(); }
  // Attaches to the scene and brings its list up to date.
  void update_neighbours(Scene& scene) {
    attach(scene);
    NeighbourList& list = state_.list();
    if (list.needs_rebuild(scene.particles, scene.box)) list.build(scene.particles, scene.box);
  }

  // Split squeeze (SqueezeSource, forces/squeeze_pair.hpp).
  bool squeeze_split() const { return split_.on; }
  const std::vector<SqueezePair>& squeeze_pairs() const override { return buf_.squeeze_pairs; }
  void take_squeeze_pairs() override { squeeze_taken_ = true; }
  std::optional<LubricationParams> squeeze_lubrication() const override {
    if constexpr ((std::is_same_v<Laws, LubricationLaw> || ...)) {
      const auto& lub = law<LubricationLaw>();
      if (lub) return lub->p;
    }
    return std::nullopt;
  }

 private:
  static void follow_in(std::tuple<std::optional<Laws>...>& laws, const SqueezeSplit& split) {
    std::apply(
        [&](auto&... law) {
          (
              [&] {
                if constexpr (requires { law->follow(split); })
                  if (law) law->follow(split);
              }(),
              ...);
        },
        laws);
  }
  void follow(const SqueezeSplit& split) {
    if (split == split_) return;
    split_ = split;
    follow_in(laws_, split);
    batch_.set_applicable(
        std::apply([](const auto&... law) { return PairBatch::can_apply(law...); }, laws_));
  }
  bool lists_squeeze() const {
    return std::apply(
        [](const auto&... law) { return ((law && pair_loop_detail::lists_squeeze(*law)) || ...); },
        laws_);
  }

  std::tuple<std::optional<Laws>...> laws_;
  PairStateOwner state_;
  PairLoopBuffers buf_;  // per-range buffers and the squeeze pairs
  PairBatch batch_;
  SqueezeSplit split_;
  bool squeeze_taken_ = true;
  bool fast_path_ = true;
};

// Out of the class, so that PairForces' instantiation (forces/pair_forces.cpp) is the only one.
template <PairLaw... Laws>
void PairLawEngine<Laws...>::attach(Scene& scene) {
  state_.attach(scene);
  follow(scene.pair_state().squeeze_split());
}

template <PairLaw... Laws>
void PairLawEngine<Laws...>::apply(Scene& scene) {
  attach(scene);
  if (!std::apply([](const auto&... law) { return (law.has_value() || ...); }, laws_)) return;
  const bool lists = lists_squeeze();
  if (lists && !squeeze_taken_)
    throw InputError(name() +
                     " leaves the squeeze term to LubricationSplitting, but none took it last "
                     "step: the scene's integrator must hold a LubricationSplitting made with "
                     "this engine");
  squeeze_taken_ = !lists;
  NeighbourList& list = state_.list();
  std::apply(
      [&](const auto&... law) {
        if (fast_path_ && batch_.handles(scene)) {
          // It keeps the list up to date; split: it lists the squeeze pairs instead of the
          // squeeze force.
          batch_.apply(scene, list, buf_, law...);
          return;
        }
        if (list.needs_rebuild(scene.particles, scene.box)) list.build(scene.particles, scene.box);
        apply_pair_laws(scene, list, buf_, scene.particle_stress_requested(), law...);
      },
      laws_);
}

template <PairLaw... Laws>
void PairLawEngine<Laws...>::add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const {
  const auto& p = scene.particles;
  if (p.size() == 0) return;
  // Distinct radii present (bidisperse scenes have two): the limits depend on pair types.
  std::vector<double> radii(p.radius);
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  auto laws = laws_;
  follow_in(laws, scene.pair_state().squeeze_split());
  std::apply(
      [&](const auto&... law) {
        (
            [&] {
              if constexpr (requires { law->add_time_step_limits(radii, scene.rho(), lim); })
                if (law) law->add_time_step_limits(radii, scene.rho(), lim);
            }(),
            ...);
      },
      laws);
}

}  // namespace densus
