#include "integrate/velocity_verlet.hpp"

#include "core/scene.hpp"

namespace densus {

void VelocityVerlet::apply(Scene& scene) {
  Particles& p = scene.particles;
  const double dt = scene.dt();
  // The sliding images move on before positions are wrapped at the new time.
  scene.box.advance(dt);
  const Box& box = scene.box;
  const Index n = p.size();
#pragma omp parallel for schedule(static) if (n >= kMinParallel)
  for (Index i = 0; i < n; ++i) {
    if (p.body[i] >= 0) continue;  // members of rigid bodies: RigidBodyIntegrator moves them
    p.v[i] += p.f[i] * (p.inv_mass[i] * dt);
    p.w[i] += p.t[i] * (p.inv_inertia[i] * dt);
    p.x[i] += p.v[i] * dt;
    box.wrap(p.x[i], p.v[i], p.image[i]);
  }
}

}  // namespace densus
