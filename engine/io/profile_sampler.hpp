// In-run coarse-graining (as MercuryDPM's in-run coarse-graining or LAMMPS' ave/chunk): an
// operation of the scene that, at each sample, forms the per-bin sums of the y-profiles from
// the engine's state with the analysis' own per-frame code (common/profile/frame_sums.hpp)
// and has the writer append them to /observables/profile_sums. `densus-analyze profiles` then
// gives the profiles and errors that snapshots of the same samples would give, for any
// steady-state window chosen afterwards, so that a run needs snapshots only where someone
// wants configurations.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "core/trigger.hpp"
#include "io/h5md_writer.hpp"
#include "io/profile_sums_layout.hpp"

namespace densus {

class ProfileSampler final : public Engine {
 public:
  // Samples with the writer's options (H5MDWriterOptions::profile, every > 0) into its file.
  explicit ProfileSampler(std::shared_ptr<H5MDWriter> writer);
  std::string name() const override { return "ProfileSampler"; }
  Stage stage() const override { return Stage::observe; }
  void apply(Scene& scene) override;
  bool wants_particle_stress(const Scene& scene) const override;
  // Every `every` steps, and the writer's last step.
  std::shared_ptr<Trigger> trigger() const;
  // The sample of the scene's current step (what apply() writes).
  void sample(const Scene& scene, const ProfileSumsOptions& options, std::size_t nbins,
              ProfileSample& out);

 private:
  bool due(Index step) const;
  std::shared_ptr<H5MDWriter> writer_;
  ProfileSample sample_;
  // Rods: each one's union volume and member count, from its first sample (rigid bodies keep
  // them; formed again they would differ in the last digits from sample to sample).
  std::vector<double> body_volume_;
  std::vector<std::size_t> members_;
};

}  // namespace densus
