// Exact volume of a sphere inside a slab y0 <= y <= y1 (spherical caps), and its periodic
// distribution over equal-width bins in y.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

namespace densus::analysis {

// y wrapped into the periodic box [0, ly).
inline double wrap_periodic(double y, double ly) {
  double w = std::fmod(y, ly);
  return w < 0 ? w + ly : w;
}

// Volume of the sphere (centre yc, radius r) between the planes y0 < y1 (no periodicity).
double sphere_slab_volume(double yc, double r, double y0, double y1);

// Adds `scale` times the sphere's volume in each of the `nbins` bins of width ly/nbins
// (periodic in y over [0, ly)) to out[b]. scale = 1 adds volumes; scale = w/V_sphere spreads
// a weight w in proportion to the overlap.
void add_sphere_to_bins(double yc, double r, double ly, std::size_t nbins, double scale,
                        std::vector<double>& out);

}  // namespace densus::analysis
