// The fused pair loop: the pair laws of an engine's registry (PairForces,
// PairLawEngine) computed on a compact list of the pairs that can interact, in a loop without
// branches that the compiler vectorises. The loop itself is in forces/pair_batch_loop.hpp; it
// takes each law's kernel through the law's traits (forces/pair_law.hpp: with_lane, or the
// law's force() in each lane), so a law registered with an engine runs in it as it is.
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
// It covers the steps without per-particle stress of both integrators: for the built-in laws
// the explicit squeeze, or the split squeeze of the implicit one (it lists the SqueezePairs),
// the log term on or off, contact with or without friction. The engines use the generic loop
// for the rest (per-particle stress, a law whose with_lane declines it: the ambient-strain
// form). Results agree with the generic loop to rounding (tests/engine/test_pair_batch.cpp,
// test_pair_laws.cpp).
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
#include "forces/pair_law.hpp"
#include "forces/range_split.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

class Scene;
struct PairLoopBuffers;  // forces/pair_loop.hpp

// Pairs per chunk of the fused loop: the chunk's outputs stay in the L1 cache between the
// vector pass and the scatter. The active-pair arrays hold this many padding pairs more.
inline constexpr int kPairChunk = 128;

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
  // gap_rel: the laws' largest reach, units of a' (lub: its h_out, none: touching pairs).
  bool update(NeighbourList& list, const Particles& p, const Box& box, double gap_rel);
  bool update(NeighbourList& list, const Particles& p, const Box& box,
              const std::optional<LubricationParams>& lub) {
    return update(list, p, box, lub ? lub->h_out : 0.0);
  }
  std::size_t size() const { return count_; }  // the arrays hold kChunk padding pairs more
  std::int64_t builds() const { return builds_; }
  double margin() const { return margin_; }

  std::vector<std::int32_t> i, j;  // particles, i < j
  std::vector<std::int64_t> k;     // the pair's index in the neighbour list (its spring)
  // (The pairs' constants, reach and lubrication coefficients, are computed from the radii
  // in the kernel: stored, they were 40 of the ~100 bytes a pair streams per step.)

 private:
  void build(const NeighbourList& list, const Particles& p, const Box& box, double gap_rel);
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
  explicit PairBatch(double margin = 0.06);
  // Whether this loop can apply the engaged laws among `laws` as they are set (one at least):
  // each law's lane kernel (with_lane, forces/pair_law.hpp) or its force() in each lane.
  template <PairLaw... Laws>
  static bool can_apply(const std::optional<Laws>&... laws);
  // The owner's laws (re)set: whether this loop can apply them (can_apply).
  void set_applicable(bool on) { applicable_ = on; }
  // True when this loop computes the step as the generic one would: laws it can apply, no
  // per-particle stress requested.
  bool handles(const Scene& scene) const;
  // Applies the engaged laws among `laws`, in this order (the forces of a pair summed in it):
  // adds the pair forces and torques to the particles, the virials and contact count to
  // scene.sums; updates the history in list.pair_state(). Rebuilds the list when due.
  // buf: the per-range buffers it shares with the generic loop; buf.squeeze_pairs is cleared,
  // or, with a law that lists squeeze pairs (the split squeeze), holds the pairs in that law's
  // range, in pair order (the warm-start impulses of the pairs out of range are zeroed).
  // Defined in forces/pair_batch_loop.hpp.
  template <PairLaw... Laws>
  void apply(Scene& scene, NeighbourList& list, PairLoopBuffers& buf,
             const std::optional<Laws>&... laws);
  const ActivePairs& active() const { return active_; }

 private:
  // The active pairs split among `ranges` ranges of particles, one thread's work each
  // (forces/range_split.hpp); remade when the active list or the thread count changes.
  void split_for(int ranges, Index n);
  ActivePairs active_;
  RangeSplit split_;
  std::int64_t split_build_ = -1;  // ActivePairs::builds() split_ was made for
  bool applicable_ = false;
};

}  // namespace densus
