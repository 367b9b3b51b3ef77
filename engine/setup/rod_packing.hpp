// Random, overlap-free packings of rods (rigid lines of n_s spheres, SPEC §3.4), optionally
// mixed with free spheres, made by the engine itself.
//
// Method (as for spheres, packing.hpp): centres uniform in the box, rod axes uniform on the
// unit sphere (isotropic); the whole geometry (member offsets and radii), inflated by
// (1 + inflate), is grown in stages of volume fraction from a dilute start to the target,
// and after each stage the harmonic member-member overlap energy is minimised with FIRE over
// rigid-body motions: each rod moves with the sum of its members' overlap forces and rotates
// with their torque (generalised coordinate: arc length at the rod's half length, so
// translation and rotation relax at comparable rates). The final stage is converged until
// every inflated overlap is below half the inflation, so that the true geometry leaves every
// pair of spheres of different bodies a gap >= inflate * a. The volume fraction counts each
// rod's union volume (overlaps of its own members once). Reproducible by seed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/rigid_bodies.hpp"
#include "core/types.hpp"

namespace densus {

class Scene;

struct RodPackingParams {
  double phi = 0.5;     // target union-volume fraction of rods + spheres
  RodShape shape;       // default AR 2 (n_s = 3, s = a)
  Index n_spheres = 0;  // free spheres mixed in
  double sphere_radius = 1.0;
  std::uint64_t seed = 1;
  double inflate = 1e-3;         // minimum final gap / a
  int max_iterations = 1000000;  // FIRE iterations over all stages before giving up

  static constexpr double max_phi() { return 0.62; }
  void validate() const;
};

struct RodPacking {
  Box box;
  RodShape shape;
  std::vector<Vec3> centre;       // rod centres of mass
  std::vector<Quat> orientation;  // body e_x -> rod axis
  std::vector<Vec3> sphere_x;     // free spheres
  double sphere_radius = 1.0;
  double phi = 0;      // achieved union-volume fraction
  double min_gap = 0;  // smallest surface gap between spheres of different bodies
  int iterations = 0;
};

// Rods that, with params.n_spheres spheres, fill `box` to the volume fraction closest to phi.
Index rods_for_phi(const Box& box, const RodPackingParams& params);
// Box with edges proportional to `aspect` holding n_rods rods (+ the spheres) at phi.
Box box_for_rods(Index n_rods, const RodPackingParams& params, const Vec3& aspect);

RodPacking rod_packing(const Box& box, Index n_rods, const RodPackingParams& params);

// Adds the packing to a scene (rods first, then the free spheres, all at rest), density rho.
void add_to_scene(const RodPacking& packing, Scene& scene, double rho = 1.0);

}  // namespace densus
