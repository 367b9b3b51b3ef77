// The fast pair loop (issue 7 point 5): the same two built-in laws as the
// generic loop of PairForces (regularised lubrication, SPEC §3.2; Hookean contact with a
// Coulomb-capped spring, SPEC §3.3), computed on a compact list of the pairs that can
// interact, in a loop without branches that the compiler vectorises.
//
// Why it is faster than the generic loop:
// - Active pairs. The neighbour list holds every pair within reach + skin; a third to a half of
//   them are beyond the lubrication cut-off at any step, and each costs a minimum image and an
//   unpredictable branch. ActivePairs keeps only the pairs within reach + margin (margin much
//   smaller than the skin, adapted to the rebuild interval), rebuilt from the neighbour list
//   when particles may have moved margin/2 (the list's own criterion; a pass over the listed
//   pairs, no cell binning).
// - Structure of arrays and no branches. Each chunk of active pairs is computed with selects
//   instead of ifs (in range, touching, sliding), so `#pragma omp simd` vectorises it, and the
//   forces are scattered to the particles in a second, scalar pass.
// - Vector units chosen at run time (GCC target_clones: x86-64-v4, v3 or baseline), so
//   binaries stay portable.
//
// It covers the steps without per-particle stress of both integrators: the explicit squeeze,
// or the split squeeze of the implicit one (it lists the SqueezePairs), the log term on or
// off, contact with or without friction. PairForces uses the generic loop for the rest
// (ambient-strain form, per-particle stress).
// Results agree with the generic loop to rounding (tests/engine/test_pair_batch.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/box.hpp"
#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "core/types.hpp"
#include "forces/hookean_contact.hpp"
#include "forces/lubrication.hpp"
#include "forces/range_split.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

class Scene;
struct PairLoopBuffers;  // forces/pair_loop.hpp

// The listed pairs within interaction reach + margin, as arrays.
class ActivePairs {
 public:
  // adaptive = false keeps the margin fixed (tests of the rebuild criterion).
  explicit ActivePairs(double margin, bool adaptive = true);
  // Brings the neighbour list (when due: NeighbourList::needs_rebuild) and then this list up
  // to date. This list is rebuilt when the neighbour list changed (generation) or when a pair
  // may have come from beyond reach + margin into reach: 2 max|displacement| + 3 |Lees-Edwards
  // offset change| > margin since its last build. Returns true when it rebuilt. The margin
  // starts at the constructor's and adapts to the rebuild interval (kFewSteps, kManySteps).
  bool update(NeighbourList& list, const Particles& p, const Box& box,
              const std::optional<LubricationParams>& lub);
  std::size_t size() const { return count_; }  // the arrays hold kChunk padding pairs more
  std::int64_t builds() const { return builds_; }
  double margin() const { return margin_; }

  std::vector<std::int32_t> i, j;  // particles, i < j
  std::vector<std::int64_t> k;     // the pair's index in the neighbour list (its spring)
  // (The pairs' constants, reach and lubrication coefficients, are computed from the radii
  // in the kernel: stored, they were 40 of the ~100 bytes a pair streams per step.)

 private:
  void build(const NeighbourList& list, const Particles& p, const Box& box,
             const std::optional<LubricationParams>& lub);
  static constexpr std::int64_t kFewSteps = 10, kManySteps = 80;
  double margin_, min_margin_;  // the margin now (adaptive) and its floor
  bool adaptive_;
  std::int64_t steps_since_build_ = 0;
  std::size_t count_ = 0;
  std::int64_t generation_ = -1;
  std::int64_t builds_ = 0;
  struct Kept {  // a pair kept at a build: particles and neighbour-list index
    std::int32_t i, j;
    std::int64_t k;
  };
  std::vector<std::vector<Kept>> kept_;  // per thread, reused
  std::vector<Vec3> x_at_build_;
  double offset_at_build_ = 0;
  // At the last build: largest displacement and offset change since the neighbour list's.
  double moved_before_ = 0, offset_before_ = 0;
};

class PairBatch {
 public:
  PairBatch(std::optional<LubricationParams> lub, std::optional<ContactParams> contact,
            double margin = 0.06);
  // True when this loop computes the step as the generic one would: no ambient-strain form,
  // no per-particle stress requested. It knows only the two built-in laws: a law added to
  // PairForces must make this false while engaged (docs/pair_laws.md).
  bool handles(const Scene& scene) const;
  // Adds the pair forces and torques to the particles, the virials and contact count to
  // scene.sums; updates the springs in list.pair_state(). Rebuilds the list when due.
  // buf: the per-range buffers it shares with the generic loop; buf.squeeze_pairs is cleared.
  // split_squeeze (PairForces::set_squeeze_split, with lubrication): the squeeze force is not
  // applied, the pairs in lubrication range are listed in buf.squeeze_pairs instead, in pair
  // order, and the warm-start impulses of the pairs out of range are zeroed.
  void apply(Scene& scene, NeighbourList& list, PairLoopBuffers& buf, bool split_squeeze);
  const ActivePairs& active() const { return active_; }

 private:
  // The active pairs split among `ranges` ranges of particles, one thread's work each
  // (forces/range_split.hpp); remade when the active list or the thread count changes.
  void split_for(int ranges, Index n);
  template <bool Split>
  void run(Scene& scene, NeighbourList& list, bool log, PairLoopBuffers& buf);
  std::optional<LubricationParams> lub_;
  std::optional<ContactParams> contact_;
  ActivePairs active_;
  RangeSplit split_;
  std::int64_t split_build_ = -1;  // ActivePairs::builds() split_ was made for
};

}  // namespace densus
