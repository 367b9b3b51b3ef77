#include "integrate/pair_blocks.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/types.hpp"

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
  number_.resize(static_cast<std::size_t>(nb_[0] * nb_[1]));
  for (int by = 0; by < nb_[0]; ++by)
    for (int bz = 0; bz < nb_[1]; ++bz) {
      const int colour = (by % py) * pz + bz % pz;
      number_[static_cast<std::size_t>(by * nb_[1] + bz)] =
          colour * blocks_per_colour_ + (by / py) * cz + bz / pz;
    }
  key_.resize(np);
  const auto nblocks = static_cast<std::size_t>(blocks());
  start_.assign(nblocks + 1, 0);
  // A counting sort, stable (within a block the list's order): each thread counts the blocks
  // of a contiguous part of the list, and its pairs of block b go after those of the parts
  // before it. The result does not depend on the thread count.
  const int nthreads = static_cast<Index>(n) >= kMinParallel ? omp_get_max_threads() : 1;
  counts_.assign(static_cast<std::size_t>(nthreads) * nblocks, 0);
#pragma omp parallel num_threads(nthreads)
  {
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      cell_y_[i] = std::clamp(static_cast<int>(p.x[i].y() * sy), 0, nb_[0] - 1);
      cell_z_[i] = std::clamp(static_cast<int>(p.x[i].z() * sz), 0, nb_[1] - 1);
    }
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t k0 = np * tid / team, k1 = np * (tid + 1) / team;
    std::size_t* mine = counts_.data() + tid * nblocks;
    for (std::size_t k = k0; k < k1; ++k) {
      const auto i = static_cast<std::size_t>(pairs[k].i), j = static_cast<std::size_t>(pairs[k].j);
      const int by = lower_block(cell_y_[i], cell_y_[j], nb_[0]);
      const int bz = lower_block(cell_z_[i], cell_z_[j], nb_[1]);
      const int b = number_[static_cast<std::size_t>(by * nb_[1] + bz)];
      key_[k] = b;
      ++mine[b];
    }
#pragma omp barrier
#pragma omp single
    {  // counts become each part's first position in each block
      std::size_t at = 0;
      for (std::size_t b = 0; b < nblocks; ++b) {
        start_[b] = at;
        for (std::size_t t = 0; t < team; ++t) {
          const std::size_t c = counts_[t * nblocks + b];
          counts_[t * nblocks + b] = at;
          at += c;
        }
      }
      start_[nblocks] = at;
    }
    for (std::size_t k = k0; k < k1; ++k)
      source_[mine[static_cast<std::size_t>(key_[k])]++] = static_cast<std::int32_t>(k);
  }
}

}  // namespace densus
