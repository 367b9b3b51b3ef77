// Sphere data, structure-of-arrays so Python sees each field as one [N, 3] numpy array.
// Velocities are lab-frame; w is the angular velocity.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace densus {

struct Particles {
  std::vector<Vec3> x, v, w;                  // position (wrapped), velocity, angular velocity
  std::vector<Vec3> f, t;                     // force and torque of the current step
  std::vector<Vec3i> image;                   // periodic image counters (for unwrapping)
  std::vector<double> radius, mass, inertia;  // inertia: moment of a solid sphere, 2/5 m a^2
  std::vector<double> inv_mass, inv_inertia;
  std::vector<int> species;  // 0 = small, 1 = large (bidisperse packings), free otherwise
  // Rigid body a sphere belongs to (index into Scene::bodies), -1 for a free sphere. Members
  // of a body are ordinary spheres to the pair loop and the drag; the rigid-body integrator
  // moves them and the neighbour list never pairs two members of the same body.
  std::vector<std::int32_t> body;
  // Wall a sphere belongs to: 0 = a free (suspension) sphere, 1 = the bottom wall, 2 = the
  // top wall (docs/walls.md). A wall particle moves rigidly at its prescribed velocity v (its
  // inverse mass and inertia are zero, so the integrators never change v or w), gets no
  // drag, and is never paired with another wall particle.
  std::vector<std::int32_t> wall;
  // Per-particle stress S_i = -(1/2) sum_j r_ij (x) F_ij (force x length), split into the
  // contact and lubrication parts; filled only on steps where an engine asks for it.
  std::vector<Mat3> stress_contact, stress_lubrication;
  // The particle's index when it was added. Scene::sort_particles() reorders the arrays
  // (memory locality of the pair loop); id is what stays attached to a particle, and what
  // writers, checkpoints and error messages use.
  std::vector<Index> id;

  Index size() const { return static_cast<Index>(x.size()); }

  // Adds a sphere of radius a and density rho at rest; returns its index.
  Index add(const Vec3& position, double a, double rho, int species_id = 0);
  void reserve(Index n);
  // Makes particle i a member of wall `wall_id` (1 bottom, 2 top) moving at `velocity`.
  void make_wall(Index i, int wall_id, const Vec3& velocity);
  // Number of wall particles (the scene has walls when > 0).
  Index wall_count() const { return wall_count_; }
  bool has_walls() const { return wall_count_ > 0; }
  // Reorders every per-particle array: the particle at new index k is the one that was at
  // order[k] (order: a permutation of 0..N-1).
  void permute(const std::vector<Index>& order);
  // True when particle k has id k for every k (no reordering since the particles were added).
  bool in_id_order() const;
  // where[id] = current index of the particle with that id.
  std::vector<Index> index_of_id() const;

 private:
  Index wall_count_ = 0;
};

}  // namespace densus
