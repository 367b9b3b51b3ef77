// Velocity Verlet for spheres, in its kick-drift (leapfrog) form, the advance of
// SplitIntegrator (integrate/split_integrator.hpp):
//   v(n+1/2) = v(n-1/2) + F(n)/m dt,  x(n+1) = x(n) + v(n+1/2) dt   (same for w with T/I).
// Forces of step n see the half-step velocities v(n-1/2), as in LAMMPS' fix nve; the
// full-step velocity v(n) = v(n-1/2) + F(n) dt / (2m) is what writers report.
// Members of rigid bodies (Particles::body >= 0) are skipped: RigidBodyIntegrator, the next
// sub-step, moves them. This sub-step also advances the Lees-Edwards images.
#pragma once

#include "core/engine.hpp"

namespace densus {

class VelocityVerlet final : public Engine {
 public:
  std::string name() const override { return "VelocityVerlet"; }
  Stage stage() const override { return Stage::integrate; }
  void apply(Scene& scene) override;
};

}  // namespace densus
