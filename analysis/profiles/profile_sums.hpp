// In-run sums of the y-profiles (/observables/profile_sums, docs/FILE_FORMAT.md): the per-bin
// sums of every sample as profile::frame_sums() forms them, written by the engine's
// ProfileSampler while the run goes on. Reading them gives the profiles a run's snapshots of
// the same samples would give, for any steady-state window chosen afterwards, without the
// snapshots.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"

namespace densus::analysis {

// The layout and the per-sample series of one run file's sums.
class ProfileSums {
 public:
  explicit ProfileSums(const RunReader& run);  // throws InputError naming what is missing
  std::size_t nbins() const { return nbins_; }
  double delta() const { return delta_; }
  const std::array<double, 3>& box() const { return box_; }  // edges at the start
  const std::vector<double>& times() const { return times_; }
  std::size_t samples() const { return times_.size(); }
  bool has_set(const std::string& set) const;  // "spheres", "bodies"
  // Ly of sample k (it changes under pressure control)
  double box_height(std::size_t k) const { return heights_.at(k); }
  Series migration_amplitude() const;
  // Sample k of `set`: bins [nbins][kBinColumns], box [kBoxColumns], alone count.
  void read(const std::string& set, std::size_t k, std::vector<double>& bins,
            std::vector<double>& box, double& alone) const;

 private:
  const RunReader& run_;
  std::size_t nbins_ = 0;
  double delta_ = 0;
  std::array<double, 3> box_{};
  std::vector<double> times_, heights_;
  std::vector<std::string> sets_;
};

// Sums the bins of a sample in groups of `factor` (a coarser layout): n, u_x and du sums add,
// phi, phi_overlap and sigma (already per bin volume) average.
void merge_bins(std::vector<double>& bins, std::size_t nbins, std::size_t factor);

}  // namespace densus::analysis
