#include "bodies/rigid_body_integrator.hpp"

#include <algorithm>
#include <cmath>

#include "core/scene.hpp"

namespace densus {

namespace {
// Rotation by the angle |omega| dt about omega, as a unit quaternion.
Quat rotation_step(const Vec3& omega, double dt) {
  const double angle = omega.norm() * dt;
  if (angle < 1e-300) return Quat::Identity();
  return Quat(Eigen::AngleAxisd(angle, omega / omega.norm()));
}
}  // namespace

void RigidBodyIntegrator::apply(Scene& scene) {
  RigidBodies& B = scene.bodies;
  Particles& p = scene.particles;
  const Box& box = scene.box;
  const double dt = scene.dt();
  const Index nb = B.size();
#pragma omp parallel for schedule(static) if (nb >= kMinParallel)
  for (Index b = 0; b < nb; ++b) {
    Vec3 F, T;
    B.loads(p, b, F, T);
    B.v[b] += F * (dt / B.mass[b]);
    B.L[b] += T * dt;
    Vec3 W = B.angular_velocity(b, B.q[b], B.L[b]);
    for (int sweep = 0; sweep < 3; ++sweep)
      W = B.angular_velocity(b, rotation_step(W, 0.5 * dt) * B.q[b], B.L[b]);
    B.q[b] = (rotation_step(W, dt) * B.q[b]).normalized();
    // Keep W consistent with the new orientation (it is what the members spin with).
    B.w[b] = B.angular_velocity(b, B.q[b], B.L[b]);
    B.x[b] += B.v[b] * dt;
    box.wrap(B.x[b], B.v[b], B.image[b]);
    B.place_members(p, box, b);
  }
}

void RigidBodyIntegrator::add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const {
  const RigidBodies& B = scene.bodies;
  const double eta = scene.eta();
  const double c = TimeStepConstants::c_drag;
  for (Index b = 0; b < B.size(); ++b) {
    const double a = scene.particles.radius[B.first[b]];
    const auto n = static_cast<double>(B.count[b]);
    double sum_x2 = 0;
    for (Index k = 0; k < B.count[b]; ++k) sum_x2 += B.offset[B.first_offset[b] + k].squaredNorm();
    const double z_rot = n * 8 * pi * eta * a * a * a;
    lim.drag = std::min(lim.drag, c * B.mass[b] / (n * 6 * pi * eta * a));
    lim.drag = std::min(lim.drag, c * B.inertia[b].x() / z_rot);
    lim.drag = std::min(lim.drag, c * std::min(B.inertia[b].y(), B.inertia[b].z()) /
                                      (6 * pi * eta * a * sum_x2 + z_rot));
  }
}

}  // namespace densus
