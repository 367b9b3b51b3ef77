// Checkpoints: the complete dynamic state of a scene between two steps (positions, half-step
// velocities, image counters, clock, Lees-Edwards offset, rigid bodies and the scene's
// per-pair state: contact springs and squeeze impulses), written to `<file>.tmp` and renamed,
// so a checkpoint on disk is always whole.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace densus {

class Scene;
class PairForces;

struct Checkpoint {
  Index step = 0;
  double time = 0, dt = 0, le_offset_unwrapped = 0;
  // Box height Ly (it changes under pressure control); NaN in checkpoints that predate it,
  // whose box is the scene's as built.
  double box_height = std::numeric_limits<double>::quiet_NaN();
  std::vector<Vec3> x, v, w;
  std::vector<Vec3i> image;
  std::vector<double> radius;
  std::vector<int> species;
  // Particles::id of each stored particle: the arrays are in the scene's (possibly sorted)
  // order, which a restore reproduces so that the run continues exactly. Checkpoints
  // written before sorting existed have none (id order).
  std::vector<Index> id;
  // Particles::wall of each stored particle (empty: no walls); a restore checks that the
  // scene has the same walls (their velocities are in v).
  std::vector<int> wall;
  std::vector<Index> pair_i, pair_j;  // pairs with a non-zero spring or impulse
  std::vector<Vec3> pair_xi;
  std::vector<double> pair_impulse;         // squeeze impulse of the last step (warm start)
  std::vector<double> pair_impulse_before;  // and of the step before (its extrapolation)
  // Rigid bodies (empty without): centre of mass, its image counters, half-step V and L,
  // orientation quaternion (w, x, y, z).
  std::vector<Vec3> body_x, body_v, body_L;
  std::vector<Vec3i> body_image;
  std::vector<Eigen::Vector4d> body_q;
};

// The scene's state, with its per-pair state when a pair engine owns it.
Checkpoint capture_checkpoint(const Scene& scene);
// Replaces `filename` atomically; the checkpoint it replaces stays as
// previous_checkpoint_name(filename) (x.checkpoint.h5 -> x.checkpoint.prev.h5).
void save_checkpoint(const Checkpoint& c, const std::string& filename);
void save_checkpoint(const Scene& scene, const std::string& filename);
std::string previous_checkpoint_name(const std::string& filename);
Checkpoint load_checkpoint(const std::string& filename);
// Puts the state back into a scene built with the same particles (same radii; the order is
// the checkpoint's) and its per-pair state into the scene's neighbour list, owned by the
// scene's pair engine first (Scene::attach_engines; a scene without one gets no pairs).
void restore_checkpoint(const Checkpoint& c, Scene& scene);
void restore_checkpoint(Scene& scene, const std::string& filename);

// The forms that took the pair engine beside the scene: a PairForces is no longer needed (the
// per-pair state is the scene's); a null one leaves the per-pair state out, as before (the
// scene's list stays as it was: a new scene starts with no springs).
Checkpoint capture_checkpoint(const Scene& scene, const PairForces* pairs);
void restore_checkpoint(const Checkpoint& c, Scene& scene, PairForces* pairs);

}  // namespace densus
