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
  if (p.has_walls()) {
    apply_with_walls(scene);
    return;
  }
#pragma omp parallel for schedule(static) if (n >= kMinParallel)
  for (Index i = 0; i < n; ++i) {
    const DragForce d =
        stokes_drag(eta, p.radius[i], flow.velocity(p.x[i]), flow.rotation(p.x[i]), p.v[i], p.w[i]);
    p.f[i] += d.f;
    p.t[i] += d.t;
  }
}

// Wall particles get no drag (their motion is prescribed; the fluid's stress on the wall is
// not part of the model), and the total drag on the suspension is kept for the momentum
// balance of a wall-bounded flow (Scene::sums.drag_force). A separate loop so that scenes
// without walls run the loop above unchanged.
void StokesDrag::apply_with_walls(Scene& scene) {
  Particles& p = scene.particles;
  const Flow& flow = scene.flow();
  const double eta = scene.eta();
  const Index n = p.size();
  double fx = 0, fy = 0, fz = 0;
#pragma omp parallel for schedule(static) reduction(+ : fx, fy, fz) if (n >= kMinParallel)
  for (Index i = 0; i < n; ++i) {
    if (p.wall[i] != 0) continue;
    const DragForce d =
        stokes_drag(eta, p.radius[i], flow.velocity(p.x[i]), flow.rotation(p.x[i]), p.v[i], p.w[i]);
    p.f[i] += d.f;
    p.t[i] += d.t;
    fx += d.f.x();
    fy += d.f.y();
    fz += d.f.z();
  }
  scene.sums.drag_force += Vec3(fx, fy, fz);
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
