// Cell list + Verlet (half) neighbour list with a skin, O(N) per build, Lees-Edwards aware.
//
// A pair (i < j) is listed when |r_ij| < a_i + a_j + gap_rel * min(a_i, a_j) + skin. The list
// Members of one rigid body and two wall particles are never paired. The list
// also carries one Vec3 of per-pair state (the tangential contact spring), which survives
// rebuilds: after a rebuild every pair that is still listed keeps its state.
#pragma once

#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace densus {

class NeighbourList {
 public:
  NeighbourList(double skin, double gap_rel);

  // True when some pair may have moved from beyond the listed range into interaction range:
  // 2 max|displacement| + 3 |change of Lees-Edwards offset| > skin (the offset term covers
  // pairs across the sheared boundary, whose images slide by the offset change).
  bool needs_rebuild(const Particles& p, const Box& box) const;
  void build(const Particles& p, const Box& box);

  double skin() const { return skin_; }
  double gap_rel() const { return gap_rel_; }
  std::int64_t builds() const { return builds_; }
  // Changes whenever the listed pairs or their indices change (a build or a permute), so
  // that structures derived from the list (forces/pair_batch.hpp) know to rebuild.
  std::int64_t generation() const { return generation_; }
  std::size_t pair_count() const { return partners_.size(); }
  // Positions and Lees-Edwards offset at the last build (what needs_rebuild compares with).
  const std::vector<Vec3>& positions_at_build() const { return x_at_build_; }
  double offset_at_build() const { return offset_at_build_; }

  // CSR half list: partners of i (all > i, ascending) are partners()[offsets()[i] ..
  // offsets()[i+1]).
  const std::vector<std::int64_t>& offsets() const { return offsets_; }
  const std::vector<std::int32_t>& partners() const { return partners_; }
  std::vector<Vec3>& pair_state() { return state_; }
  const std::vector<Vec3>& pair_state() const { return state_; }
  // Second per-pair state, carried over rebuilds the same way: the squeeze impulses of the
  // last step and of the one before (LubricationSplitting's Gauss-Seidel passes start from
  // their linear extrapolation; 0 = the pair was not lubricated then).
  std::vector<double>& pair_impulse() { return impulse_; }
  const std::vector<double>& pair_impulse() const { return impulse_; }
  std::vector<double>& pair_impulse_before() { return impulse_before_; }
  const std::vector<double>& pair_impulse_before() const { return impulse_before_; }

  // The particles were reordered (particle i is now new_index[i]): relabels the listed pairs
  // and their state, keeping i < j (a pair whose ends swap gets its spring negated, since the
  // spring is j's displacement relative to i; the squeeze impulses are symmetric).
  void permute(const std::vector<Index>& new_index);

  // Sets the state of pair (i, j), i != j; the pair must be listed (used by checkpoints).
  void set_pair_state(Index i, Index j, const Vec3& s, double impulse = 0.0,
                      double impulse_before = 0.0);

 private:
  double skin_, gap_rel_;
  std::vector<std::int64_t> offsets_;
  std::vector<std::int32_t> partners_;
  std::vector<Vec3> state_;
  std::vector<double> impulse_, impulse_before_;
  // The arrays of the build before, reused by the next build (no allocation, no fill).
  std::vector<std::int32_t> spare_partners_;
  std::vector<Vec3> spare_state_;
  std::vector<double> spare_impulse_, spare_impulse_before_;
  std::vector<Vec3> x_at_build_;
  double offset_at_build_ = 0;
  std::int64_t builds_ = 0;
  std::int64_t generation_ = 0;
  Index n_at_build_ = -1;
};

}  // namespace densus
