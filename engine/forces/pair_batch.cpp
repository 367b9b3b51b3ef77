#include "forces/pair_batch.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/scene.hpp"
#include "forces/pair_loop.hpp"

// libmvec's vector logarithm (glibc), so that the log-term loop vectorises: glibc's <math.h>
// declares its SIMD variants only under -ffast-math, which this code does not use. libmvec's
// log is accurate to 4 ulp (glibc manual, "Errors in Math Functions").
extern "C" {
#pragma omp declare simd notinbranch
double log(double);
}

#include "forces/pair_batch_loop.hpp"

namespace densus {

ActivePairs::ActivePairs(double margin, bool adaptive)
    : margin_(margin), min_margin_(0.5 * margin), adaptive_(adaptive) {
  require(std::isfinite(margin) && margin > 0, "active-pair margin", margin,
          "finite and > 0 (units of a)");
}

namespace {
// Largest |x - x0| over the particles, minimum image by conditional shifts (both sets are
// wrapped positions, and the current Lees-Edwards offset is used, as Box::minimum_image does).
double max_displacement(const std::vector<Vec3>& x, const std::vector<Vec3>& x0, const Box& box) {
  const double lx = box.edges().x(), ly = box.edges().y(), lz = box.edges().z();
  const double off = box.le_offset();
  double max2 = 0;
  const auto n = static_cast<std::ptrdiff_t>(x.size());
  // Threaded as the engines' particle loops are, so each thread reads its own share.
#pragma omp parallel for reduction(max : max2) schedule(static) if (n >= kMinParallel)
  for (std::ptrdiff_t q = 0; q < n; ++q) {
    double dx = x[q].x() - x0[q].x(), dy = x[q].y() - x0[q].y(), dz = x[q].z() - x0[q].z();
    const double ky = (dy > 0.5 * ly ? 1.0 : 0.0) - (dy < -0.5 * ly ? 1.0 : 0.0);
    dy -= ky * ly;
    dx -= ky * off;
    for (int s = 0; s < 2; ++s) dx += (dx < -0.5 * lx ? lx : 0.0) - (dx > 0.5 * lx ? lx : 0.0);
    dz += (dz < -0.5 * lz ? lz : 0.0) - (dz > 0.5 * lz ? lz : 0.0);
    max2 = std::max(max2, dx * dx + dy * dy + dz * dz);
  }
  return std::sqrt(max2);
}
}  // namespace

bool ActivePairs::update(NeighbourList& list, const Particles& p, const Box& box, double gap_rel) {
  ++steps_since_build_;
  const bool same_list = list.generation() == generation_ && x_at_build_.size() == p.x.size();
  if (same_list) {
    // One pass over the particles decides for both lists. Since the active build, particles
    // moved at most `moved`; since the list's build at most moved + moved_before (triangle
    // inequality), and the same for the Lees-Edwards offset, so the list's own test
    // (NeighbourList::needs_rebuild) is needed only when that bound exceeds its skin.
    const double moved = max_displacement(p.x, x_at_build_, box);
    const double doff = std::abs(box.unwrapped_offset() - offset_at_build_);
    const bool list_fresh =
        2 * (moved + moved_before_) + 3 * (doff + offset_before_) <= list.skin();
    if (list_fresh && 2 * moved + 3 * doff <= margin_) return false;
    if (!list_fresh && list.needs_rebuild(p, box)) list.build(p, box);
    // The margin adapts to how fast the particles move: a rebuild costs about a third of a
    // step, a pair beyond reach in the list a few percent of a pair in reach. Rebuilt within
    // a few steps (the implicit integrator's large step, a fast rattler in a large box):
    // twice the margin, up to the list's skin; lasting long: half, down to a floor.
    if (adaptive_ && list.generation() == generation_) {
      if (steps_since_build_ < kFewSteps) margin_ = std::min(2 * margin_, list.skin());
      if (steps_since_build_ > kManySteps) margin_ = std::max(0.5 * margin_, min_margin_);
    }
  } else if (list.needs_rebuild(p, box)) {
    list.build(p, box);
  }
  build(list, p, box, gap_rel);
  return true;
}

void ActivePairs::build(const NeighbourList& list, const Particles& p, const Box& box,
                        double gap_rel) {
  const auto& offsets = list.offsets();
  const auto& partners = list.partners();
  const Index n = p.size();
  // Threads take contiguous ranges of particles (static schedule) and keep their pairs in
  // order; joined in thread order the list is sorted by i, whatever the thread count.
  const int nthreads = n >= kMinParallel ? omp_get_max_threads() : 1;
  kept_.resize(static_cast<std::size_t>(nthreads));
#pragma omp parallel num_threads(nthreads)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    auto& mine = kept_[tid];
    mine.clear();
#pragma omp for schedule(static)
    for (Index a = 0; a < n; ++a) {
      const double ai = p.radius[a];
      for (std::int64_t q = offsets[a]; q < offsets[a + 1]; ++q) {
        const Index b = partners[q];
        const double aj = p.radius[b];
        Vec3 d = p.x[b] - p.x[a];
        box.minimum_image(d);
        const double reach = ai + aj + gap_rel * std::min(ai, aj);
        if (d.squaredNorm() < (reach + margin_) * (reach + margin_))
          mine.push_back(Kept{static_cast<std::int32_t>(a), static_cast<std::int32_t>(b), q});
      }
    }
    // (the loop's implicit barrier: every thread's pairs are counted)
#pragma omp single
    {
      std::size_t total = 0;
      for (std::size_t t = 0; t < team; ++t) total += kept_[t].size();
      count_ = total;
      // Resized, not cleared: only what grows is initialised. kPairChunk padding pairs follow.
      for (auto* v : {&i, &j}) v->resize(total + kPairChunk);
      k.resize(total + kPairChunk);
    }
    std::size_t at = 0;
    for (std::size_t t = 0; t < tid; ++t) at += kept_[t].size();
    for (const Kept& e : mine) {
      i[at] = e.i;
      j[at] = e.j;
      k[at] = e.k;
      ++at;
    }
  }
  // Padding for the last chunk: pairs of particle 0 with itself (computed, never used).
  for (std::size_t q = count_; q < count_ + kPairChunk; ++q) {
    i[q] = 0;
    j[q] = 0;
    k[q] = 0;
  }
  x_at_build_ = p.x;
  offset_at_build_ = box.unwrapped_offset();
  moved_before_ = max_displacement(p.x, list.positions_at_build(), box);
  offset_before_ = std::abs(offset_at_build_ - list.offset_at_build());
  generation_ = list.generation();
  ++builds_;
  steps_since_build_ = 0;
}

PairBatch::PairBatch(double margin) : active_(margin) {}

bool PairBatch::handles(const Scene& scene) const {
  return applicable_ && !scene.particle_stress_requested();
}

void PairBatch::split_for(int ranges, Index n) {
  // (A change of N rebuilds the active list, so its build count covers that too.)
  if (split_.ranges == ranges && split_build_ == active_.builds()) return;
  split_build_ = active_.builds();
  const std::size_t pairs = active_.size();
  const std::int32_t* I = active_.i.data();
  split_.build(
      ranges, n, pairs, active_.j.data(), [&](std::size_t s) { return I[s]; },
      [&](Index a) {  // pairs are sorted by i
        return std::lower_bound(I, I + pairs, static_cast<std::int32_t>(a)) - I;
      });
}

// The fused loop for PairForces' laws (BuiltInPairLaws, forces/pair_forces.hpp), instantiated here:
// this file is compiled with the options it vectorises with and sees libmvec's log above.
template void PairBatch::apply(Scene&, NeighbourList&, PairLoopBuffers&,
                               const std::optional<LubricationLaw>&,
                               const std::optional<HookeanContactLaw>&);
template bool PairBatch::can_apply(const std::optional<LubricationLaw>&,
                                   const std::optional<HookeanContactLaw>&);

}  // namespace densus
