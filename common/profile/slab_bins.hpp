// The y-slabs of a periodic box and the per-particle pieces of their sums that need more than
// a bin index: the exact volume of a sphere inside a slab, the local velocity fluctuation du,
// and the union volume of a rod's overlapping member spheres. Shared by the engine's in-run
// profile sampler and the analysis, so that both bin a frame with the same code.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

namespace densus::profile {

// nbins equal slabs across y of a box lx x ly x lz.
struct SlabGeometry {
  double lx = 1, ly = 1, lz = 1;
  std::size_t nbins = 1;
  double width() const { return ly / static_cast<double>(nbins); }
  double bin_volume() const { return lx * lz * width(); }
};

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

// du_i = |(u_y, u_z)_i - mean over the particles with |y_j - y_i| <= delta (periodic, i
// included)|. `alone` (optional) counts the particles whose window holds no other particle.
// Throws std::invalid_argument unless the arrays have equal lengths and 0 < delta < ly/2.
std::vector<double> velocity_fluctuation(const std::vector<double>& y,
                                         const std::vector<double>& uy,
                                         const std::vector<double>& uz, double ly, double delta,
                                         std::size_t* alone = nullptr);

// Lens volume of two spheres (radii r1, r2, centre distance d); 0 when apart.
double lens_volume(double r1, double r2, double d);

// The union volume of one rod: the sum of its members' volumes (radii r) less the pairwise lens
// overlaps, with d(x, z) the distance of members x < z.
double rod_union_volume(const std::vector<double>& r,
                        const std::function<double(std::size_t, std::size_t)>& d);

// The union volume of each rod (rod_union_volume): the sum of its members' volumes less their
// pairwise lens overlaps (exact when no three members overlap, i.e. spacing >= a). position: [n][3]
// of all spheres, body[i]: rod of sphere i (-1 free); box: edges (minimum image). members_per_body
// gets each rod's member count.
std::vector<double> rod_union_volumes(const std::vector<double>& position,
                                      const std::vector<double>& radius,
                                      const std::vector<std::int32_t>& body, std::size_t n_bodies,
                                      const std::array<double, 3>& box,
                                      std::vector<std::size_t>& members_per_body);

// Migration amplitude of one frame: the RMS over slabs of width ~4a (round(Ly/4), at least 2)
// of the solid volume (r^3) by sphere centre, relative to its mean.
double migration_amplitude(const std::vector<double>& sphere_y, const std::vector<double>& radius,
                           double ly);

}  // namespace densus::profile
