// What the in-run profile sampler (io/profile_sampler.hpp) writes into the run file, and the
// options that fix it: the sampling interval, the slabs in y and the du window. Fixed when the
// run starts (stored as attributes of /observables/profile_sums, docs/FILE_FORMAT.md) because
// the sums of a sample cannot be rebinned with another window afterwards.
#pragma once

#include <cstddef>

#include "core/types.hpp"
#include "profile/frame_sums.hpp"

namespace densus {

struct ProfileSumsOptions {
  Index every = 0;         // steps between samples; 0: no in-run sums
  double bin_width = 1.0;  // requested; the actual width is Ly / round(Ly / bin_width)
  double delta = 0.1;      // du window half-width (SPEC §6)
};

// One sample: the sums of the spheres (rod members as spheres) and, with rods, of the rods by
// centre of mass, the migration amplitude and the box height of the step.
struct ProfileSample {
  profile::FrameSums spheres, bodies;
  double migration_amplitude = 0, box_height = 0;
};

// Number of slabs for a requested width (as the analysis' bins_for_width); throws InputError
// naming profile_bin_width unless 0 < bin_width <= ly.
std::size_t profile_bins(double bin_width, double ly);

}  // namespace densus
