// The generic pair loop: owns the neighbour list, the contact history (as the list's pair
// state) and the stress sums, and applies the enabled pair kernels to every listed pair.
#pragma once

#include <optional>
#include <vector>

#include "core/engine.hpp"
#include "core/neighbour_list.hpp"
#include "forces/hookean_contact.hpp"
#include "forces/lubrication.hpp"

namespace densus {

class PairForces final : public Engine {
 public:
  PairForces(std::optional<LubricationParams> lubrication, std::optional<ContactParams> contact,
             double skin = 0.3);
  std::string name() const override { return "PairForces"; }
  void apply(Scene& scene) override;
  void add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const override;

  const std::optional<LubricationParams>& lubrication() const { return lub_; }
  const std::optional<ContactParams>& contact() const { return contact_; }
  NeighbourList& neighbours() { return list_; }
  const NeighbourList& neighbours() const { return list_; }
  // Ensures the list is current (used before restoring a checkpoint's contact history).
  void update_neighbours(const Scene& scene);

 private:
  template <bool Lub, bool Contact, bool Stress>
  void loop(Scene& scene);
  std::optional<LubricationParams> lub_;
  std::optional<ContactParams> contact_;
  NeighbourList list_;
  // Per-thread force/torque/stress buffers (thread 0 writes straight into the particles).
  std::vector<std::vector<Vec3>> f_buf_, t_buf_;
  std::vector<std::vector<Mat3>> sc_buf_, sl_buf_;
};

}  // namespace densus
