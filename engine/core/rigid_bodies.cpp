#include "core/rigid_bodies.hpp"

#include <cmath>
#include <limits>

#include "core/errors.hpp"

namespace densus {

Index RigidBodies::add_rod(Particles& p, const Box& box, const RodShape& shape, const Vec3& centre,
                           const Quat& orientation, double rho, int species_id) {
  shape.validate();
  for (int d = 0; d < 3; ++d) require_finite("rod centre", centre[d]);
  const double qn = orientation.norm();
  require(std::isfinite(qn) && qn > 1e-12, "rod orientation |q|", qn, "finite and > 0");
  require(p.size() + shape.n_s < std::numeric_limits<std::int32_t>::max(), "particles",
          static_cast<double>(p.size()), "< 2^31 with the rod's members");
  const RodProperties props = rod_properties(shape, rho);
  const Index b = size();
  x.push_back(centre);
  image.push_back(Vec3i::Zero());
  Vec3 dummy = Vec3::Zero();
  box.wrap(x.back(), dummy, image.back());
  v.push_back(Vec3::Zero());
  L.push_back(Vec3::Zero());
  w.push_back(Vec3::Zero());
  q.push_back(orientation.normalized());
  mass.push_back(props.mass);
  volume.push_back(props.volume);
  inertia.push_back(props.principal());
  first.push_back(p.size());
  count.push_back(shape.n_s);
  first_offset.push_back(members());
  n_s.push_back(shape.n_s);
  spacing.push_back(shape.spacing);
  const double m_member = props.mass / shape.n_s;
  for (const Vec3& d : shape.member_offsets()) {
    offset.push_back(d);
    const Index i = p.add(x[b], shape.radius, rho, species_id);
    p.body[i] = static_cast<std::int32_t>(b);
    p.mass[i] = m_member;
    p.inv_mass[i] = 1.0 / m_member;
  }
  place_members(p, box, b);
  return b;
}

Vec3 RigidBodies::angular_velocity(Index b, const Quat& orientation, const Vec3& l) const {
  const Eigen::Matrix3d Q = orientation.toRotationMatrix();
  const Vec3 body = Q.transpose() * l;
  return Q * body.cwiseQuotient(inertia[b]);
}

void RigidBodies::set_velocity(Index b, const Vec3& velocity, const Vec3& angular) {
  v[b] = velocity;
  w[b] = angular;
  L[b] = inertia_lab(b) * angular;
}

Eigen::Matrix3d RigidBodies::inertia_lab(Index b) const {
  const Eigen::Matrix3d Q = rotation(b);
  return Q * inertia[b].asDiagonal() * Q.transpose();
}

void RigidBodies::place_members(Particles& p, const Box& box, Index b) const {
  const Eigen::Matrix3d Q = rotation(b);
  for (Index k = 0; k < count[b]; ++k) {
    const Index i = first[b] + k;
    const Vec3 arm = Q * offset[first_offset[b] + k];
    p.x[i] = x[b] + arm;
    p.v[i] = v[b] + w[b].cross(arm);
    p.w[i] = w[b];
    p.image[i] = image[b];
    box.wrap(p.x[i], p.v[i], p.image[i]);
  }
}

void RigidBodies::place_all_members(Particles& p, const Box& box) const {
  const Index nb = size();
#pragma omp parallel for schedule(static) if (nb >= kMinParallel)
  for (Index b = 0; b < nb; ++b) place_members(p, box, b);
}

void RigidBodies::loads(const Particles& p, Index b, Vec3& force, Vec3& torque) const {
  const Eigen::Matrix3d Q = rotation(b);
  force.setZero();
  torque.setZero();
  for (Index k = 0; k < count[b]; ++k) {
    const Index i = first[b] + k;
    const Vec3 arm = Q * offset[first_offset[b] + k];  // r_m - R without periodic wrapping
    force += p.f[i];
    torque += arm.cross(p.f[i]) + p.t[i];
  }
}

}  // namespace densus
