#include "forces/pair_forces.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

PairForces::PairForces(std::optional<LubricationParams> lubrication,
                       std::optional<ContactParams> contact, double skin)
    : lub_(lubrication), contact_(contact) {
  if (lub_) lub_->validate();
  if (contact_) contact_->validate();
  // The list reaches as far as the farthest law (contact alone needs only touching pairs).
  state_ = std::make_shared<PairState>(
      key_, NeighbourList(
                skin, std::apply([](const auto&... law) { return max_reach(law...); }, laws())));
  laws_changed();
}

void PairForces::set_squeeze_split(bool on, double contact_dt_factor) {
  squeeze_split_ = on;
  contact_dt_factor_ = contact_dt_factor;
  laws_changed();
}

void PairForces::laws_changed() {
  batch_.set_applicable(
      std::apply([](const auto&... law) { return PairBatch::can_apply(law...); }, laws()));
}

void PairForces::attach(Scene& scene) {
  if (state_.get() == &scene.pair_state()) return;
  // A scene whose per-pair state is another engine's (or nobody's) takes this engine's list
  // with its springs, as the engine's own list went with it before the scene held it; a copy
  // of a scene this engine ran on keeps its own.
  if (scene.pair_state().owner() != key_) scene.pair_state() = *state_;
  state_ = scene.pair_state_ptr();
}

std::optional<LubricationLaw> PairForces::lubrication_law() const {
  if (!lub_) return std::nullopt;
  return LubricationLaw{*lub_, squeeze_split_};
}

std::optional<HookeanContactLaw> PairForces::contact_law() const {
  if (!contact_) return std::nullopt;
  return HookeanContactLaw{*contact_, (squeeze_split_ && lub_) ? contact_dt_factor_ : 1.0};
}

void PairForces::update_neighbours(Scene& scene) {
  attach(scene);
  NeighbourList& list = state_->list();
  if (list.needs_rebuild(scene.particles, scene.box)) list.build(scene.particles, scene.box);
}

void PairForces::add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const {
  const auto& p = scene.particles;
  if (p.size() == 0) return;
  // Distinct radii present (bidisperse scenes have two): the limits depend on pair types.
  std::vector<double> radii(p.radius);
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  const double rho = scene.rho();
  std::apply(
      [&](const auto&... law) {
        (
            [&] {
              if constexpr (requires { law->add_time_step_limits(radii, rho, lim); })
                if (law) law->add_time_step_limits(radii, rho, lim);
            }(),
            ...);
      },
      laws());
}

void PairForces::apply(Scene& scene) {
  const auto laws = this->laws();
  if (!std::apply([](const auto&... law) { return (law.has_value() || ...); }, laws)) return;
  if (squeeze_split_ && !squeeze_taken_)
    throw InputError(
        "PairForces leaves the squeeze term to LubricationSplitting, but no "
        "LubricationSplitting ran after it last step: add it to scene.engines after the force "
        "engines and before VelocityVerlet");
  squeeze_taken_ = !(squeeze_split_ && lub_);
  attach(scene);
  NeighbourList& list = state_->list();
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
      laws);
}

}  // namespace densus
