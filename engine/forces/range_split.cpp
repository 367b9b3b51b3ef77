#include "forces/range_split.hpp"

#include <algorithm>

namespace densus {

std::size_t RangeSplit::owner(std::int32_t b) const {
  return static_cast<std::size_t>(
      std::upper_bound(first.begin() + 1, first.end() - 1, static_cast<Index>(b)) -
      (first.begin() + 1));
}

void RangeSplit::find_outside(std::size_t pairs, const std::int32_t* J) {
  const auto R = static_cast<std::size_t>(ranges);
  outside.resize(R);
  by_owner.resize(R);
  if (R == 1) {  // no outside partners: the loops write every force straight (no dst)
    outside[0].clear();
    by_owner[0].assign(2, 0);
    dst.clear();
    return;
  }
  dst.resize(pairs);  // every entry is written below
  // Each range's slots and destinations depend only on its own pairs: one range per thread.
  // (At the implicit integrator's large step the active list is rebuilt every ~12 steps; done
  // on one thread, this split took ~5 % of the 2-thread pair loop at N 1000.)
  const auto rs = static_cast<std::ptrdiff_t>(R);
#pragma omp parallel for schedule(static, 1) num_threads(ranges)
  for (std::ptrdiff_t rr = 0; rr < rs; ++rr) {
    const auto r = static_cast<std::size_t>(rr);
    auto& out = outside[r];
    out.clear();
    for (std::size_t s = begin[r]; s < begin[r + 1]; ++s)
      if (owner(J[s]) != r) out.push_back(J[s]);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    for (std::size_t s = begin[r]; s < begin[r + 1]; ++s)
      dst[s] = owner(J[s]) == r
                   ? J[s]
                   : -1 - static_cast<std::int32_t>(std::lower_bound(out.begin(), out.end(), J[s]) -
                                                    out.begin());
    auto& bo = by_owner[r];
    bo.resize(R + 1);
    for (std::size_t o = 0; o <= R; ++o)
      bo[o] = static_cast<std::size_t>(
          std::lower_bound(out.begin(), out.end(), static_cast<std::int32_t>(first[o])) -
          out.begin());
  }
}

}  // namespace densus
