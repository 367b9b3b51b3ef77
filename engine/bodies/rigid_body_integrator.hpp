// Rigid-body integrator for rods (SPEC §3.4, §4), consistent with VelocityVerlet's
// kick-drift (leapfrog) form: a sub-step of SplitIntegrator, run after VelocityVerlet (which
// moves the free spheres and advances the Lees-Edwards images). Per body, with F and T summed from
// the members (RigidBodies::loads):
//   V(n+1/2) = V(n-1/2) + F(n)/M dt,   L(n+1/2) = L(n-1/2) + T(n) dt,
//   R(n+1)   = R(n) + V(n+1/2) dt,
//   q(n+1)   = exp(W dt) q(n): exact rotation by the angle |W| dt about W, with
//   W = Q I^-1 Q^T L(n+1/2) evaluated at the mid-step orientation q(n+1/2) = exp(W dt/2) q(n)
//   (fixed-point iteration, 3 sweeps): the implicit-midpoint rotation, second order and
//   norm-preserving (q is renormalised against rounding).
// Then the members are placed rigidly: r_m = R + Q d_m, u_m = V + W x (r_m - R), w_m = W, so
// the next force evaluation sees the half-step velocities, as the free spheres do.
// Because L is updated by the exact sum of torques and the drift does not change
// sum M R x V, sum_b (M R x V + L) changes only by the total torque of the pair forces,
// which is zero for central forces (tests/engine/test_rods_dynamics.cpp).
#pragma once

#include "core/engine.hpp"

namespace densus {

class RigidBodyIntegrator final : public Engine {
 public:
  std::string name() const override { return "RigidBodyIntegrator"; }
  Stage stage() const override { return Stage::integrate; }
  void apply(Scene& scene) override;
  // Drag relaxation limits of the bodies (assuming Stokes drag on every member):
  // c_drag M / (n_s 6 pi eta a) and c_drag I_k / zeta_k for the rotational drag
  // zeta_axial = n_s 8 pi eta a^3, zeta_transverse = sum 6 pi eta a x_m^2 + n_s 8 pi eta a^3.
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override;
};

}  // namespace densus
