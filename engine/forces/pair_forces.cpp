#include "forces/pair_forces.hpp"

#include <algorithm>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

PairForces::PairForces(std::optional<LubricationParams> lubrication,
                       std::optional<ContactParams> contact, double skin)
    : lub_(lubrication),
      contact_(contact),
      // The list reaches as far as the farthest law (contact alone needs only touching pairs).
      state_(NeighbourList(
          skin, std::apply([](const auto&... law) { return max_reach(law...); }, laws_for({})))) {
  if (lub_) lub_->validate();
  if (contact_) contact_->validate();
  laws_changed();
}

void PairForces::follow_split(const Scene& scene) {
  const SqueezeSplit& s = scene.pair_state().squeeze_split();
  if (s == split_) return;
  split_ = s;
  laws_changed();
}

void PairForces::laws_changed() {
  batch_.set_applicable(
      std::apply([](const auto&... law) { return PairBatch::can_apply(law...); }, laws()));
}

void PairForces::attach(Scene& scene) {
  state_.attach(scene);
  follow_split(scene);
}

std::optional<LubricationLaw> PairForces::lubrication_law() const {
  return std::get<0>(laws_for(split_));
}

std::optional<HookeanContactLaw> PairForces::contact_law() const {
  return std::get<1>(laws_for(split_));
}

std::tuple<std::optional<LubricationLaw>, std::optional<HookeanContactLaw>> PairForces::laws_for(
    const SqueezeSplit& split) const {
  std::optional<LubricationLaw> lub;
  std::optional<HookeanContactLaw> con;
  if (lub_) lub = LubricationLaw{*lub_, split.on};
  if (contact_)
    con = HookeanContactLaw{*contact_, (split.on && lub_) ? split.contact_dt_factor : 1.0};
  return {lub, con};
}

void PairForces::update_neighbours(Scene& scene) {
  attach(scene);
  NeighbourList& list = state_.list();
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
      laws_for(scene.pair_state().squeeze_split()));  // the scene's integrator's request
}

void PairForces::apply(Scene& scene) {
  attach(scene);
  const auto laws = this->laws();
  if (!std::apply([](const auto&... law) { return (law.has_value() || ...); }, laws)) return;
  if (split_.on && !squeeze_taken_)
    throw InputError(
        "PairForces leaves the squeeze term to LubricationSplitting, but none took it last "
        "step: the scene's integrator must hold a LubricationSplitting made with this engine");
  squeeze_taken_ = !(split_.on && lub_);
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
      laws);
}

}  // namespace densus
