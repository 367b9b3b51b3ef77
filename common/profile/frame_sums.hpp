// The per-bin sums of one frame that the y-profiles (SPEC §6) average over frames: the one
// implementation of the binning, used by the engine's in-run sampler (io/profile_sampler.hpp)
// and by the analysis' ProfileAccumulator on snapshots, so that profiles from in-run sums and
// from snapshots of the same samples agree by construction.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "profile/slab_bins.hpp"

namespace densus::profile {

// Layout of one bin's row (kBinColumns values; V_b = bin volume):
//   n: particle centres, phi: sum of particle volumes / V_b, phi_overlap: sum of exact
//   sphere/slab overlap volumes / V_b, ux: sum u_x, du: sum du_i, sigma: sum S_i / V_b [3][3].
constexpr std::size_t kN = 0, kPhi = 1, kPhiOv = 2, kUx = 3, kDu = 4, kSig = 5, kBinColumns = 14;
// Layout of the whole box's row: phi, the mean du, sigma = sum S_i / V [3][3].
constexpr std::size_t kBoxPhi = 0, kBoxDu = 1, kBoxSig = 2, kBoxColumns = 11;
// Column names (for the run file's attributes), in the layouts' order.
extern const std::array<const char*, kBinColumns> kBinColumnNames;
extern const std::array<const char*, kBoxColumns> kBoxColumnNames;

// The per-particle input of one frame.
struct ParticleData {
  std::vector<double> y, ux, uy, uz;
  std::vector<double> stress;  // [n][9], S_i (force x length)
  std::vector<double> volume;  // solid volume carried by each particle
  // spheres used for the exact overlap estimate: centre y, radius, weight = volume carried
  // by that sphere (members of a rod carry their share of the union volume)
  std::vector<double> sphere_y, sphere_r, sphere_volume;
};

struct FrameSums {
  std::vector<double> bins;  // [nbins][kBinColumns]
  std::array<double, kBoxColumns> box{};
  std::size_t alone = 0;  // particles whose du window held no other particle
};

// The sums of frame `p` in the slabs of `g` with the du window half-width `delta`. Throws
// std::invalid_argument for arrays of unequal lengths or delta outside (0, Ly/2).
void frame_sums(const ParticleData& p, const SlabGeometry& g, double delta, FrameSums& out);

}  // namespace densus::profile
