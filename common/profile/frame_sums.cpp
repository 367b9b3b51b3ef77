#include "profile/frame_sums.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace densus::profile {

const std::array<const char*, kBinColumns> kBinColumnNames = {
    "n",        "phi",      "phi_overlap", "ux",       "du",       "sigma_xx", "sigma_xy",
    "sigma_xz", "sigma_yx", "sigma_yy",    "sigma_yz", "sigma_zx", "sigma_zy", "sigma_zz"};
const std::array<const char*, kBoxColumns> kBoxColumnNames = {
    "phi",      "du",       "sigma_xx", "sigma_xy", "sigma_xz", "sigma_yx",
    "sigma_yy", "sigma_yz", "sigma_zx", "sigma_zy", "sigma_zz"};

void frame_sums(const ParticleData& p, const SlabGeometry& g, double delta, FrameSums& out) {
  const std::size_t n = p.y.size(), nb = g.nbins;
  if (p.ux.size() != n || p.uy.size() != n || p.uz.size() != n || p.volume.size() != n ||
      p.stress.size() != 9 * n || p.sphere_r.size() != p.sphere_y.size() ||
      p.sphere_volume.size() != p.sphere_y.size())
    throw std::invalid_argument("frame_sums: per-particle arrays of different lengths");
  if (nb < 1) throw std::invalid_argument("frame_sums: no bins");
  const double w = g.width(), vb = g.bin_volume(), vbox = g.lx * g.ly * g.lz;
  const auto du = velocity_fluctuation(p.y, p.uy, p.uz, g.ly, delta, &out.alone);
  out.bins.assign(nb * kBinColumns, 0.0);
  out.box.fill(0.0);
  for (std::size_t i = 0; i < n; ++i) {
    auto b = static_cast<std::size_t>(std::floor(wrap_periodic(p.y[i], g.ly) / w));
    b = std::min(b, nb - 1);
    double* r = &out.bins[b * kBinColumns];
    r[kN] += 1;
    r[kPhi] += p.volume[i] / vb;
    r[kUx] += p.ux[i];
    r[kDu] += du[i];
    for (std::size_t q = 0; q < 9; ++q) {
      r[kSig + q] += p.stress[9 * i + q] / vb;
      out.box[kBoxSig + q] += p.stress[9 * i + q] / vbox;
    }
    out.box[kBoxPhi] += p.volume[i] / vbox;
    out.box[kBoxDu] += du[i] / static_cast<double>(n);
  }
  std::vector<double> ov(nb, 0.0);
  for (std::size_t s = 0; s < p.sphere_y.size(); ++s) {
    const double r = p.sphere_r[s];
    const double vs = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    add_sphere_to_bins(wrap_periodic(p.sphere_y[s], g.ly), r, g.ly, nb, p.sphere_volume[s] / vs,
                       ov);
  }
  for (std::size_t b = 0; b < nb; ++b) out.bins[b * kBinColumns + kPhiOv] = ov[b] / vb;
}

}  // namespace densus::profile
