#include "profiles/velocity_fluctuation.hpp"

#include "core/error.hpp"
#include "profile/slab_bins.hpp"

namespace densus::analysis {

std::vector<double> velocity_fluctuation(const std::vector<double>& y,
                                         const std::vector<double>& uy,
                                         const std::vector<double>& uz, double ly, double delta,
                                         std::size_t* alone) {
  // checked here so that bad input raises the analysis' InputError, as its other checks do
  if (uy.size() != y.size() || uz.size() != y.size())
    throw InputError("velocity_fluctuation: y, uy, uz of different lengths");
  require(delta > 0 && 2 * delta < ly, "delta", delta, "0 < delta < Ly/2");
  return profile::velocity_fluctuation(y, uy, uz, ly, delta, alone);
}

}  // namespace densus::analysis
