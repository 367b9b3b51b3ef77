#include "io/full_step_state.hpp"

#include "core/scene.hpp"

namespace densus {

void FullStepState::compute(const Scene& scene) {
  const Particles& p = scene.particles;
  const double half = 0.5 * scene.dt();
  const std::size_t n = p.x.size();
  v.resize(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = p.v[i] + p.f[i] * (half * p.inv_mass[i]);
  // Rigid bodies: full-step V = V + F dt/(2M), L = L + T dt/2, W = Q I^-1 Q^T L (with the
  // orientation of this step); members move rigidly with them.
  const RigidBodies& B = scene.bodies;
  const auto nb = static_cast<std::size_t>(B.size());
  body_v.resize(nb);
  body_w.resize(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    Vec3 F, T;
    B.loads(p, static_cast<Index>(b), F, T);
    body_v[b] = B.v[b] + F * (half / B.mass[b]);
    body_w[b] = B.angular_velocity(static_cast<Index>(b), B.q[b], B.L[b] + T * half);
    const Eigen::Matrix3d Q = B.rotation(static_cast<Index>(b));
    for (Index k = 0; k < B.count[b]; ++k) {
      const auto i = static_cast<std::size_t>(B.first[b] + k);
      const Vec3 arm = Q * B.offset[static_cast<std::size_t>(B.first_offset[b] + k)];
      v[i] = p.v[i] + (body_v[b] - B.v[b]) + (body_w[b] - B.w[b]).cross(arm);
    }
  }
}

}  // namespace densus
