// Exact volume of a sphere inside a slab y0 <= y <= y1 (spherical caps), and its periodic
// distribution over equal-width bins in y: the shared per-frame code (common/profile/), under
// the analysis' names.
#pragma once

#include "profile/slab_bins.hpp"

namespace densus::analysis {

using profile::add_sphere_to_bins;
using profile::sphere_slab_volume;
using profile::wrap_periodic;

}  // namespace densus::analysis
