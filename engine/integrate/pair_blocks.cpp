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

int block_of(double x, double length, int nb) {
  if (nb == 1) return 0;
  return std::clamp(static_cast<int>(x / length * nb), 0, nb - 1);
}

// The lower of two adjacent blocks (periodic): bj is bi - 1, bi or bi + 1 modulo nb.
int lower_block(int bi, int bj, int nb) {
  if (nb == 1) return 0;
  return (bj - bi + nb) % nb == nb - 1 ? bj : bi;
}
}  // namespace

void PairBlocks::order(const std::vector<SqueezePair>& pairs, const Particles& p, const Box& box,
                       double reach, std::vector<SqueezePair>& out) {
  const double ly = box.edges().y(), lz = box.edges().z();
  nb_[0] = blocks_along(ly, reach);
  nb_[1] = blocks_along(lz, reach);
  const int py = nb_[0] == 1 ? 1 : 2, pz = nb_[1] == 1 ? 1 : 2;  // parities per direction
  const int cy = nb_[0] / py, cz = nb_[1] / pz;                  // blocks per parity
  colours_ = py * pz;
  blocks_per_colour_ = cy * cz;
  const std::size_t np = pairs.size();
  key_.resize(np);
  start_.assign(static_cast<std::size_t>(blocks()) + 1, 0);
  for (std::size_t k = 0; k < np; ++k) {
    const Vec3& xi = p.x[pairs[k].i];
    const Vec3& xj = p.x[pairs[k].j];
    const int by = lower_block(block_of(xi.y(), ly, nb_[0]), block_of(xj.y(), ly, nb_[0]), nb_[0]);
    const int bz = lower_block(block_of(xi.z(), lz, nb_[1]), block_of(xj.z(), lz, nb_[1]), nb_[1]);
    const int colour = (by % py) * pz + bz % pz;
    const int b = colour * blocks_per_colour_ + (by / py) * cz + bz / pz;
    key_[k] = b;
    ++start_[static_cast<std::size_t>(b) + 1];
  }
  for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
  out.resize(np);
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t k = 0; k < np; ++k) out[fill_[static_cast<std::size_t>(key_[k])]++] = pairs[k];
}

}  // namespace densus
