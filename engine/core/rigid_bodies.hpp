// Rigid bodies (rods) made of member spheres (SPEC §3.4).
//
// The members are ordinary entries of Particles (with Particles::body = the body's index), so
// the pair loop, the drag, the per-particle stress and the writer treat them as spheres. Each
// body keeps its own state; the members' positions, velocities and spins follow from it:
//   r_m = R + Q(q) d_m,   u_m = V + W x (Q d_m),   w_m = W,
// with R the centre of mass (wrapped into the box, with image counters), V its velocity,
// L the angular momentum about the centre of mass (lab frame), W = Q I^-1 Q^T L the angular
// velocity, q the orientation quaternion (body -> lab; body axis e_x is the rod axis) and
// d_m the body-frame member offsets. As for spheres (velocity_verlet.hpp), V, L and W are
// half-step values between steps; writers report full-step ones.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "core/rod_geometry.hpp"
#include "core/types.hpp"

namespace densus {

using Quat = Eigen::Quaterniond;

struct RigidBodies {
  std::vector<Vec3> x;       // centre of mass R (wrapped)
  std::vector<Vec3i> image;  // periodic image counters of R
  std::vector<Vec3> v;       // centre-of-mass velocity V (lab frame)
  std::vector<Vec3> L;       // angular momentum about the centre of mass (lab frame)
  std::vector<Vec3> w;       // angular velocity W = Q I^-1 Q^T L (kept in step with L and q)
  std::vector<Quat> q;       // orientation, body -> lab
  std::vector<double> mass, volume;
  std::vector<Vec3> inertia;        // principal moments, body frame
  std::vector<Index> first, count;  // members are particles [first, first + count)
  std::vector<Vec3> offset;         // body-frame offset d_m of each member, by particle
                                    // index minus first of its body: offset[first_offset + k]
  std::vector<Index> first_offset;
  std::vector<int> n_s;         // shape: number of members (rods)
  std::vector<double> spacing;  // shape: centre spacing

  Index size() const { return static_cast<Index>(x.size()); }
  Index members() const { return static_cast<Index>(offset.size()); }

  // Appends a rod (its n_s members appended to `p`, contiguous) with centre of mass `centre`,
  // orientation `orientation` (body e_x -> rod axis) and density rho, at rest; returns its
  // index. Members get mass M/n_s each (so member masses add up to the body's) and the radius
  // of the shape; species is `species_id`.
  Index add_rod(Particles& p, const Box& box, const RodShape& shape, const Vec3& centre,
                const Quat& orientation, double rho, int species_id = 0);

  // Rotation matrix body -> lab of body b.
  Eigen::Matrix3d rotation(Index b) const { return q[b].toRotationMatrix(); }
  // W = Q I^-1 Q^T L for orientation q.
  Vec3 angular_velocity(Index b, const Quat& orientation, const Vec3& l) const;
  // Sets V and W (L follows) of body b.
  void set_velocity(Index b, const Vec3& velocity, const Vec3& angular_velocity);
  // Members' positions, image counters, velocities and spins from the body state.
  void place_members(Particles& p, const Box& box, Index b) const;
  void place_all_members(Particles& p, const Box& box) const;
  // Sum of the members' forces and torques: F = sum F_m, T = sum (r_m - R) x F_m + T_m.
  void loads(const Particles& p, Index b, Vec3& force, Vec3& torque) const;
  // Lab-frame inertia tensor Q I Q^T.
  Eigen::Matrix3d inertia_lab(Index b) const;
};

}  // namespace densus
