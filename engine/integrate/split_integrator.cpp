#include "integrate/split_integrator.hpp"

#include "core/scene.hpp"
#include "core/time_step.hpp"

namespace densus {

SplitIntegrator::SplitIntegrator(std::shared_ptr<LubricationSplitting> squeeze)
    : squeeze_(std::move(squeeze)) {}

SqueezeSplit SplitIntegrator::squeeze_split() const {
  if (!squeeze_) return {};
  // The implicit squeeze stabilises the contacts' normal motion too: a longer contact limit.
  return {true, squeeze_->scheme() == LubricationSplitting::Scheme::Implicit
                    ? TimeStepConstants::c_contact_implicit / TimeStepConstants::c_contact
                    : 1.0};
}

void SplitIntegrator::attach(Scene& scene) {
  scene.pair_state().set_squeeze_split(squeeze_split());
}

std::vector<std::shared_ptr<Engine>> SplitIntegrator::pre_observe_steps(const Scene&) const {
  if (!squeeze_) return {};
  return {squeeze_};
}

std::vector<std::shared_ptr<Engine>> SplitIntegrator::advance_steps(const Scene& scene) const {
  if (scene.bodies.size() == 0) return {verlet_};
  return {verlet_, bodies_};
}

}  // namespace densus
