#include "forces/drag_engine.hpp"

#include <algorithm>

#include "core/scene.hpp"
#include "forces/stokes_drag.hpp"

namespace densus {

void StokesDrag::apply(Scene& scene) {
  Particles& p = scene.particles;
  const Flow& flow = scene.flow();
  const double eta = scene.eta();
  const Index n = p.size();
#pragma omp parallel for schedule(static) if (n >= kMinParallel)
  for (Index i = 0; i < n; ++i) {
    const DragForce d =
        stokes_drag(eta, p.radius[i], flow.velocity(p.x[i]), flow.rotation(p.x[i]), p.v[i], p.w[i]);
    p.f[i] += d.f;
    p.t[i] += d.t;
  }
}

void StokesDrag::add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const {
  const auto& p = scene.particles;
  for (Index i = 0; i < p.size(); ++i) {
    const double a = p.radius[i];
    lim.drag =
        std::min(lim.drag, TimeStepConstants::c_drag * p.mass[i] / (6 * pi * scene.eta() * a));
    // Rotational relaxation I / (8 pi eta a^3) is 1/(20/3)... of the same order; include it.
    lim.drag = std::min(
        lim.drag, TimeStepConstants::c_drag * p.inertia[i] / (8 * pi * scene.eta() * a * a * a));
  }
}

}  // namespace densus
