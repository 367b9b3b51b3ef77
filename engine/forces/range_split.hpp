// How both pair loops (forces/pair_batch.cpp, forces/pair_loop.hpp) share a step among
// threads: each thread owns a contiguous range of particles i and computes the pairs (i, j),
// i < j, of its range.
//
// A pair's force on j goes straight into the particle arrays when j is in the pair's own range
// (no other range writes there: the other ranges' forces on it wait in their own buffers);
// otherwise into a slot of the range's small buffer of "outside partners", added to the
// particles after the loop by the range that owns them. With particles in spatial order the
// outside partners are those across the one or two range boundaries, O(N^2/3), where
// per-thread copies of the whole force array cost O(N) per thread and step to clear and to sum.
//
// Ranges hold about equal numbers of pairs, not of particles: with i < j the particles late
// in the order hold fewer pairs (their partners across the periodic boundary come first and
// hold the pair), so equal particle ranges would leave the last thread idle for a tenth of the
// loop at N 1000.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/types.hpp"

namespace densus {

struct RangeSplit {
  int ranges = 0;
  std::vector<Index> first;        // ranges + 1: each range's first particle
  std::vector<std::size_t> begin;  // ranges + 1: each range's first pair
  std::vector<std::int32_t> dst;   // per pair: j, or -1 - slot for an outside partner (ranges > 1)
  std::vector<std::vector<std::int32_t>> outside;  // per range: its slots' particles, sorted
  // per range r: outside[r] slots [by_owner[r][o], by_owner[r][o + 1]) lie in range o
  std::vector<std::vector<std::size_t>> by_owner;

  // Splits `pairs` pairs of n particles, sorted by their first particle, into `count` ranges.
  // i_of(s): the first particle of pair s; first_pair(i): the first pair whose first particle
  // is i or above; J: the pairs' second particles. One range: no dst, no slots.
  template <class FirstParticle, class FirstPair>
  void build(int count, Index n, std::size_t pairs, const std::int32_t* J, FirstParticle&& i_of,
             FirstPair&& first_pair) {
    const auto R = static_cast<std::size_t>(count);
    ranges = count;
    first.resize(R + 1);
    begin.resize(R + 1);
    for (std::size_t r = 0; r <= R; ++r) {
      first[r] = (r == 0 || pairs == 0) ? 0 : r == R ? n : static_cast<Index>(i_of(pairs * r / R));
      begin[r] = r == R ? pairs : static_cast<std::size_t>(first_pair(first[r]));
    }
    find_outside(pairs, J);
  }

  // The range holding particle b.
  std::size_t owner(std::int32_t b) const;

  // Adds to target[particle] what the other ranges left in their slots for the particles of
  // range `own`, in range order (so the sums do not depend on the threads' timing).
  template <class T>
  void add_outside(std::size_t own, T* target, const std::vector<std::vector<T>>& slots) const {
    for (std::size_t r = 0; r < static_cast<std::size_t>(ranges); ++r) {
      if (r == own) continue;
      const auto& targets = outside[r];
      for (std::size_t e = by_owner[r][own]; e < by_owner[r][own + 1]; ++e)
        target[targets[e]] += slots[r][e];
    }
  }

 private:
  void find_outside(std::size_t pairs, const std::int32_t* J);
};

}  // namespace densus
