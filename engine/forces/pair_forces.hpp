// The generic pair loop: owns the neighbour list, the contact history (as the list's pair
// state) and the stress sums, and applies the enabled pair kernels to every listed pair.
#pragma once

#include <optional>
#include <vector>

#include "core/engine.hpp"
#include "core/neighbour_list.hpp"
#include "forces/hookean_contact.hpp"
#include "forces/lubrication.hpp"
#include "forces/pair_batch.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

class PairForces final : public Engine {
 public:
  PairForces(std::optional<LubricationParams> lubrication, std::optional<ContactParams> contact,
             double skin = 0.3);
  std::string name() const override { return "PairForces"; }
  void apply(Scene& scene) override;
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override;
  // The contact history and warm-start impulses follow the particles.
  void reorder_particles(const std::vector<Index>& new_index) override { list_.permute(new_index); }

  const std::optional<LubricationParams>& lubrication() const { return lub_; }
  const std::optional<ContactParams>& contact() const { return contact_; }
  NeighbourList& neighbours() { return list_; }
  const NeighbourList& neighbours() const { return list_; }
  // Ensures the list is current (used before restoring a checkpoint's contact history).
  void update_neighbours(const Scene& scene);

  // Split squeeze: the loop does not apply the squeeze term but lists the lubricated pairs
  // (squeeze_pairs()) for a splitting integrator, which must run later in the same step and
  // call take_squeeze_pairs(). Set by LubricationSplitting; off = explicit squeeze force.
  // contact_dt_factor scales the contact limit of the time step in split mode (see
  // TimeStepConstants::c_contact_implicit).
  void set_squeeze_split(bool on, double contact_dt_factor = 1.0) {
    squeeze_split_ = on;
    contact_dt_factor_ = contact_dt_factor;
  }
  bool squeeze_split() const { return squeeze_split_; }
  const std::vector<SqueezePair>& squeeze_pairs() const { return squeeze_pairs_; }
  // Marks this step's squeeze pairs as integrated (checked at the next step).
  void take_squeeze_pairs() { squeeze_taken_ = true; }

  // The vectorised loop over active pairs (forces/pair_batch.hpp) computes the steps it
  // handles; off = the generic loop always (same results to rounding; for tests and
  // benchmarks).
  void set_fast_path(bool on) { fast_path_ = on; }
  bool fast_path() const { return fast_path_; }
  const PairBatch& batch() const { return batch_; }

 private:
  template <bool Lub, bool Contact, bool Stress>
  void loop(Scene& scene);
  std::optional<LubricationParams> lub_;
  std::optional<ContactParams> contact_;
  NeighbourList list_;
  // Per-thread force/torque/stress buffers (thread 0 writes straight into the particles).
  std::vector<std::vector<Vec3>> f_buf_, t_buf_;
  std::vector<std::vector<Mat3>> sc_buf_, sl_buf_;
  bool squeeze_split_ = false;
  double contact_dt_factor_ = 1.0;
  bool squeeze_taken_ = true;
  std::vector<SqueezePair> squeeze_pairs_;
  std::vector<std::vector<SqueezePair>> sq_buf_;  // per thread, concatenated in thread order
  PairBatch batch_;
  bool fast_path_ = true;
};

}  // namespace densus
