// The datasets of /observables/profile_sums (docs/FILE_FORMAT.md): laid out by the writer
// before its file goes live (SWMR allows no new datasets afterwards), appended to for every
// sample of the ProfileSampler.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/types.hpp"
#include "h5/h5.hpp"
#include "io/profile_sums_layout.hpp"

namespace densus {

class Scene;

class ProfileSumsSeries {
 public:
  // Creates the group under `observables` with the layout's attributes: the slabs of the
  // scene's box for options.bin_width, the du window, the particle sets (spheres, and bodies
  // with rods). Throws InputError naming profile_bin_width or profile_delta when out of range.
  static ProfileSumsSeries create(const Scene& scene, const ProfileSumsOptions& options,
                                  const h5::Group& observables);
  // The series of an existing file (a resumed run); none when it has no in-run sums.
  static std::optional<ProfileSumsSeries> open(const h5::Group& observables);
  std::size_t nbins() const { return nbins_; }
  // Every series, for truncation on resume.
  std::vector<h5::TimeSeries>& series() { return series_; }
  // Appends one sample (throws InputError when its bins do not match the layout).
  void append(Index step, double time, const ProfileSample& sample) const;

 private:
  ProfileSumsSeries(std::size_t nbins, bool bodies) : nbins_(nbins), bodies_(bodies) {}
  std::size_t nbins_;
  bool bodies_;
  // per set (spheres, then bodies): bins, box, alone; then migration_amplitude, box_height
  std::vector<h5::TimeSeries> series_;
};

}  // namespace densus
