#include "integrate/pair_blocks.hpp"

#include <algorithm>
#include <cmath>

namespace densus {

namespace {
// Blocks along an edge of length L at least `width` wide: an even number >= 4, or 1 (with 2
// or 3 blocks the lower block of a pair could touch every block).
int blocks_along(double length, double width) {
  const int most = static_cast<int>(std::floor(length / width));
  const int even = most - most % 2;
  return even >= 4 ? even : 1;
}

// The lower of two adjacent blocks (periodic): bj is bi - 1, bi or bi + 1 modulo nb.
int lower_block(int bi, int bj, int nb) {
  const int d = bj - bi;
  if (d == 0 || d == 1 || d == 1 - nb) return bi;
  return bj;  // d == -1 or d == nb - 1
}
}  // namespace

void PairBlocks::order(const std::vector<SqueezePair>& pairs, const Particles& p, const Box& box,
                       double reach) {
  const double ly = box.edges().y(), lz = box.edges().z();
  nb_[0] = blocks_along(ly, reach);
  nb_[1] = blocks_along(lz, reach);
  const int py = nb_[0] == 1 ? 1 : 2, pz = nb_[1] == 1 ? 1 : 2;  // parities per direction
  const int cy = nb_[0] / py, cz = nb_[1] / pz;                  // blocks per parity
  colours_ = py * pz;
  blocks_per_colour_ = cy * cz;
  const std::size_t np = pairs.size();
  source_.resize(np);
  if (colours_ == 1) {  // one block: the list's own order
    start_.assign({0, np});
    for (std::size_t k = 0; k < np; ++k) source_[k] = static_cast<std::int32_t>(k);
    return;
  }
  // Block of every particle in y and z, and the number of each (y, z) block in the
  // colour-major order, looked up rather than recomputed per pair.
  const auto n = static_cast<std::size_t>(p.size());
  cell_y_.resize(n);
  cell_z_.resize(n);
  const double sy = nb_[0] / ly, sz = nb_[1] / lz;
  for (std::size_t i = 0; i < n; ++i) {
    cell_y_[i] = std::clamp(static_cast<int>(p.x[i].y() * sy), 0, nb_[0] - 1);
    cell_z_[i] = std::clamp(static_cast<int>(p.x[i].z() * sz), 0, nb_[1] - 1);
  }
  number_.resize(static_cast<std::size_t>(nb_[0] * nb_[1]));
  for (int by = 0; by < nb_[0]; ++by)
    for (int bz = 0; bz < nb_[1]; ++bz) {
      const int colour = (by % py) * pz + bz % pz;
      number_[static_cast<std::size_t>(by * nb_[1] + bz)] =
          colour * blocks_per_colour_ + (by / py) * cz + bz / pz;
    }
  key_.resize(np);
  start_.assign(static_cast<std::size_t>(blocks()) + 1, 0);
  for (std::size_t k = 0; k < np; ++k) {
    const auto i = static_cast<std::size_t>(pairs[k].i), j = static_cast<std::size_t>(pairs[k].j);
    const int by = lower_block(cell_y_[i], cell_y_[j], nb_[0]);
    const int bz = lower_block(cell_z_[i], cell_z_[j], nb_[1]);
    const int b = number_[static_cast<std::size_t>(by * nb_[1] + bz)];
    key_[k] = b;
    ++start_[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < np; ++k)
    source_[fill_[static_cast<std::size_t>(key_[k])]++] = static_cast<std::int32_t>(k);
}

}  // namespace densus
