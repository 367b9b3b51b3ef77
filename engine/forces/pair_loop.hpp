// The generic pair loop: applies a compile-time list of pair laws (forces/pair_law.hpp) to
// every pair of a neighbour list, and owns what the laws share: the geometry of the pair
// (computed once), the contact history (the list's pair state), the virial sums (contact and
// lubrication parts), the per-particle stress, the contact count and the split squeeze list.
//
// The loop is instantiated for each list of laws (fold expressions, no run-time dispatch per
// pair); apply_pair_laws picks the instantiation for the laws that are engaged. PairForces
// (forces/pair_forces.hpp) applies the built-in laws with it, PairLawEngine
// (forces/pair_law_engine.hpp) any list of laws. How to add a law: docs/pair_laws.md.
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/scene.hpp"
#include "forces/pair_law.hpp"
#include "forces/range_split.hpp"
#include "forces/squeeze_pair.hpp"

namespace densus {

// What the loops keep between steps: per range of particles (forces/range_split.hpp), the
// forces, torques and stresses on its outside partners and its squeeze pairs; the squeeze
// pairs of the last step (split mode); and the generic loop's split of the neighbour list.
struct PairLoopBuffers {
  std::vector<std::vector<Vec3>> f, t;
  std::vector<std::vector<Mat3>> sc, sl;
  std::vector<SqueezePair> squeeze_pairs;
  std::vector<std::vector<SqueezePair>> sq;  // per range, concatenated in range order
  RangeSplit split;                          // the generic loop's
  std::int64_t split_generation = -1;        // NeighbourList::generation() it was made for

  // Joins the ranges' squeeze lists into squeeze_pairs, in range order, each range copying
  // its own part. Called by every thread of a parallel region (an orphaned single inside).
  void join_squeeze_pairs(std::size_t tid, std::size_t team) {
#pragma omp single
    {
      std::size_t total = 0;
      for (const auto& b : sq) total += b.size();
      squeeze_pairs.resize(total);
    }
    for (std::size_t rr = tid; rr < sq.size(); rr += team) {
      std::size_t at = 0;
      for (std::size_t r = 0; r < rr; ++r) at += sq[r].size();
      std::copy(sq[rr].begin(), sq[rr].end(),
                squeeze_pairs.begin() + static_cast<std::ptrdiff_t>(at));
    }
  }
};

namespace pair_loop_detail {

// The per-pair lambdas below are part of the loop's body: GCC would call some of them.
#if defined(__GNUC__)
#define DENSUS_INLINE_LAMBDA __attribute__((always_inline))
#else
#define DENSUS_INLINE_LAMBDA
#endif

// w += d (x) f, w row-major 3x3: plain scalar code (Eigen's 3x3 outer product with an
// accumulation costs several times more instructions in this loop).
inline void add_outer(double* w, const Vec3& d, const Vec3& f) {
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) w[3 * a + b] += d[a] * f[b];
}

// Box::minimum_image for the pair loop: separations of wrapped positions are within a box
// or two of the nearest image, so conditional shifts replace the divisions and libm
// roundings; anything farther (or not finite: a diverging run) takes the rounding path.
// Returns ky, the y periods subtracted.
struct FastImage {
  double lx, ly, lz, hx, hy, hz, offset;
  explicit FastImage(const Box& b)
      : lx(b.edges().x()),
        ly(b.edges().y()),
        lz(b.edges().z()),
        hx(0.5 * lx),
        hy(0.5 * ly),
        hz(0.5 * lz),
        offset(b.le_offset()) {}
  static double wrap(double& x, double l, double h) {
    if (x <= h && x >= -h) return 0;  // the common case (false for NaN)
    if (!(std::abs(x) < 2.5 * l)) {
      const double k = std::nearbyint(x / l);
      x -= k * l;
      return k;
    }
    double k = 0;
    for (int s = 0; s < 3 && x > h; ++s) {
      x -= l;
      k += 1;
    }
    for (int s = 0; s < 3 && x < -h; ++s) {
      x += l;
      k -= 1;
    }
    return k;
  }
  double operator()(Vec3& d) const {
    const double ky = wrap(d.y(), ly, hy);
    d.x() -= ky * offset;
    wrap(d.x(), lx, hx);
    wrap(d.z(), lz, hz);
    return ky;
  }
};

template <class L>
bool applies_force(const L& law) {
  if constexpr (requires { law.applies_force(); })
    return law.applies_force();
  else
    return true;
}

template <class L>
bool lists_squeeze(const L& law) {
  if constexpr (requires { law.lists_squeeze_pairs(); })
    return law.lists_squeeze_pairs();
  else
    return false;
}

// The pair is beyond the law's range: its history is forgotten (as the contact kernel does).
template <class L>
inline void forget(const L& law, std::int64_t slot, const PairStep& step, Vec3* state) {
  if constexpr (L::kHistory) state[slot].setZero();
  if constexpr (requires { law.forget(slot, step); }) law.forget(slot, step);
}

template <bool Stress, class... Laws, std::size_t... I>
void loop(std::index_sequence<I...>, Scene& scene, NeighbourList& list, PairLoopBuffers& buf,
          const Laws&... laws_in) {
  constexpr int kGapLaws = ((Laws::kRange == PairRange::gap ? 1 : 0) + ... + 0);
  static_assert(((Laws::kHistory ? 1 : 0) + ... + 0) <= 1,
                "at most one pair law keeps the pair's history (the list has one Vec3 a pair)");
  Particles& p = scene.particles;
  const Box& box = scene.box;
  const Index n = p.size();
  const auto& offsets = list.offsets();
  const auto& partners = list.partners();
  Vec3* state = list.pair_state().data();
  // Threads pay off only for larger systems; small ones run on one thread. Each thread takes
  // a range of particles i (forces/range_split.hpp), cut anew when the list changes.
  const int ranges = n >= kMinParallel ? omp_get_max_threads() : 1;
  const auto R = static_cast<std::size_t>(ranges);
  RangeSplit& sp = buf.split;
  if (sp.ranges != ranges || buf.split_generation != list.generation()) {
    const std::int64_t* off = offsets.data();
    sp.build(
        ranges, n, list.pair_count(), partners.data(),
        [&](std::size_t k) {  // the particle whose partners hold pair k
          return std::upper_bound(off, off + n + 1, static_cast<std::int64_t>(k)) - off - 1;
        },
        [&](Index i) { return off[i]; });
    buf.split_generation = list.generation();
  }
  buf.f.resize(R);
  buf.t.resize(R);
  for (std::size_t r = 0; r < R; ++r) {
    buf.f[r].assign(sp.outside[r].size(), Vec3::Zero());
    buf.t[r].assign(sp.outside[r].size(), Vec3::Zero());
  }
  if (Stress) {
    buf.sc.resize(R);
    buf.sl.resize(R);
    for (std::size_t r = 0; r < R; ++r) {
      buf.sc[r].assign(sp.outside[r].size(), Mat3::Zero());
      buf.sl[r].assign(sp.outside[r].size(), Mat3::Zero());
    }
  }
  const bool split = (lists_squeeze(laws_in) || ...);
  buf.sq.resize(R);
  // Interaction range of a pair: the largest reach of the laws (contact alone: touching pairs).
  const double gap_rel = std::max({0.0, law_reach(laws_in)...});
  if (gap_rel > list.gap_rel())
    throw std::logic_error("pair loop: a pair law reaches beyond the neighbour list's range");
  // With several gap laws, those that reach less than the list test their own range.
  const std::array<bool, sizeof...(Laws)> outer{(law_reach(laws_in) >= gap_rel)...};
  const PairStep step_shared{scene.dt(), &scene.flow(), box.le_velocity(),
                             list.pair_impulse().data(), list.pair_impulse_before().data()};
  const FastImage image(box);
  const double le_velocity = box.le_velocity();
  // Per range: sum over its pairs of d (x) f_i (= -W, W = r_ij (x) F_ij with F_ij = -f_i),
  // contact and lubrication parts, and its contacts; summed in range order below.
  struct RangeSums {
    double wc[9], wl[9];
    Index contacts;
  };
  std::vector<RangeSums> sums(
      R, RangeSums{{0, 0, 0, 0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0, 0, 0, 0}, 0});
  Vec3* const f = p.f.data();
  Vec3* const t = p.t.data();
  Mat3* const sc = p.stress_contact.data();
  Mat3* const sl = p.stress_lubrication.data();
  const std::int32_t* const dst = R > 1 ? sp.dst.data() : nullptr;

#pragma omp parallel num_threads(ranges) if (ranges > 1)
  {
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
    const auto team = static_cast<std::size_t>(omp_get_num_threads());
    const std::tuple<Laws...> laws{laws_in...};  // this thread's copies
    const PairStep step = step_shared;
    for (std::size_t rr = tid; rr < R; rr += team) {
      Vec3* const fo = buf.f[rr].data();
      Vec3* const to = buf.t[rr].data();
      Mat3* const sco = Stress ? buf.sc[rr].data() : nullptr;
      Mat3* const slo = Stress ? buf.sl[rr].data() : nullptr;
      // This range's squeeze list is filled in a local vector (its buffer moved in and out):
      // the vector headers in buf.sq share a cache line, and push_back on them from two
      // threads made the split pair loop slower on 2 threads than on 1 (false sharing).
      std::vector<SqueezePair> squeeze;
      squeeze.swap(buf.sq[rr]);
      squeeze.clear();
      double wc[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, wl[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
      Index contacts = 0;
      for (Index i = sp.first[rr]; i < sp.first[rr + 1]; ++i) {
        const Vec3 xi = p.x[i], vi = p.v[i], wi = p.w[i];
        const double ai = p.radius[i];
        Vec3 fi_sum = Vec3::Zero(), ti_sum = Vec3::Zero();
        for (std::int64_t k = offsets[i]; k < offsets[i + 1]; ++k) {
          const Index j = partners[k];
          const double aj = p.radius[j];
          Vec3 d = p.x[j] - xi;
          const double ky = image(d);
          const double r2 = d.squaredNorm();
          const double reach = ai + aj + gap_rel * std::min(ai, aj);
          if (r2 >= reach * reach) {
            (forget(std::get<I>(laws), k, step, state), ...);
            continue;
          }
          PairGeometry g = pair_shape(d, std::sqrt(r2), ai, aj);
          const PairSite site{
              static_cast<std::int32_t>(i), static_cast<std::int32_t>(j), k, d, ky, xi, step};
          // Which laws act on the pair: touching laws on overlaps, a gap law within its reach
          // (the list's test above when it reaches farthest).
          const std::array<bool, sizeof...(Laws)> in{[&]() DENSUS_INLINE_LAMBDA {
            using L = std::tuple_element_t<I, std::tuple<Laws...>>;
            if constexpr (L::kRange == PairRange::touching)
              return g.h < 0;
            else if constexpr (kGapLaws == 1)
              return true;
            else
              return outer[I] || g.h < std::get<I>(laws).reach() * g.a_min;
          }()...};
          if (((in[I] && std::get<I>(laws).needs_velocity()) || ...)) {
            Vec3 dv = p.v[j] - vi;
            dv.x() -= ky * le_velocity;
            add_pair_velocity(g, dv, wi, p.w[j]);
          }
          // Where j's share goes: j itself in this range, else its slot (one range: j).
          const std::int32_t to_j = dst ? dst[k] : static_cast<std::int32_t>(j);
          Vec3& fj = to_j >= 0 ? f[to_j] : fo[-1 - to_j];
          Vec3& tj = to_j >= 0 ? t[to_j] : to[-1 - to_j];
          // Each law in list order: its kernel, then the sums it adds to.
          (
              [&]() DENSUS_INLINE_LAMBDA {
                using L = std::tuple_element_t<I, std::tuple<Laws...>>;
                const L& law = std::get<I>(laws);
                if (!in[I]) {
                  forget(law, k, step, state);
                  return;
                }
                if constexpr (requires { law.squeeze_pair(g, site); })
                  if (law.lists_squeeze_pairs()) squeeze.push_back(law.squeeze_pair(g, site));
                if (!applies_force(law)) return;
                PairForce out;
                bool acted;
                if constexpr (L::kHistory)
                  acted = law.force(g, site, state[k], out);
                else
                  acted = law.force(g, site, out);
                if (!acted) return;
                if constexpr (L::kContact) ++contacts;
                fi_sum += out.f_i;
                fj -= out.f_i;
                if (law.torques()) {
                  ti_sum += out.torque_i;
                  tj += out.torque_j;
                }
                add_outer(L::kStress == StressPart::contact ? wc : wl, d, out.f_i);
                if constexpr (Stress) {
                  const bool contact_part = L::kStress == StressPart::contact;
                  Mat3* s = contact_part ? sc : sl;
                  Mat3* so = contact_part ? sco : slo;
                  const Mat3 half = 0.5 * d * out.f_i.transpose();
                  s[i] += half;
                  (to_j >= 0 ? s[to_j] : so[-1 - to_j]) += half;
                }
              }(),
              ...);
        }
        f[i] += fi_sum;
        t[i] += ti_sum;
      }
      std::copy(wc, wc + 9, sums[rr].wc);
      std::copy(wl, wl + 9, sums[rr].wl);
      sums[rr].contacts = contacts;
      buf.sq[rr].swap(squeeze);
    }
    if (R > 1) {
      // Each range adds what the other ranges left for its particles, in range order.
#pragma omp barrier
      // The squeeze pairs of all ranges in range order, each range copying its own part.
      if (split) buf.join_squeeze_pairs(tid, team);
      for (std::size_t o = tid; o < R; o += team) {
        sp.add_outside(o, f, buf.f);
        sp.add_outside(o, t, buf.t);
        if (Stress) {
          sp.add_outside(o, sc, buf.sc);
          sp.add_outside(o, sl, buf.sl);
        }
      }
    }
  }
  if (split && R == 1) buf.squeeze_pairs.swap(buf.sq[0]);  // no copy; buffers keep capacity
  if (!split) buf.squeeze_pairs.clear();
  Mat3 wc_total = Mat3::Zero(), wl_total = Mat3::Zero();
  Index contacts_total = 0;
  for (const RangeSums& sum : sums) {
    wc_total -= Eigen::Map<const Mat3>(sum.wc);
    wl_total -= Eigen::Map<const Mat3>(sum.wl);
    contacts_total += sum.contacts;
  }
  scene.sums.virial_contact += wc_total;
  scene.sums.virial_lubrication += wl_total;
  scene.sums.contacts += contacts_total;
}

// Collects the engaged laws (pointers, in order) and runs the loop instantiated for them.
template <bool Stress, class... Done>
void run_engaged(Scene& scene, NeighbourList& list, PairLoopBuffers& buf,
                 std::tuple<const Done*...> done) {
  if constexpr (sizeof...(Done) > 0)
    std::apply(
        [&](const Done*... law) {
          loop<Stress>(std::index_sequence_for<Done...>{}, scene, list, buf, *law...);
        },
        done);
}

template <bool Stress, class... Done, class First, class... Rest>
void run_engaged(Scene& scene, NeighbourList& list, PairLoopBuffers& buf,
                 std::tuple<const Done*...> done, const std::optional<First>& first,
                 const std::optional<Rest>&... rest) {
  if (first)
    run_engaged<Stress>(scene, list, buf, std::tuple_cat(done, std::tuple<const First*>(&*first)),
                        rest...);
  else
    run_engaged<Stress>(scene, list, buf, done, rest...);
}

}  // namespace pair_loop_detail

// Applies `laws` (all of them; none: nothing) to the pairs of `list`, which must be current and
// reach as far as the laws do. stress: fill the per-particle stress too.
template <PairLaw... Laws>
void pair_loop(Scene& scene, NeighbourList& list, PairLoopBuffers& buf, bool stress,
               const Laws&... laws) {
  if constexpr (sizeof...(Laws) > 0) {
    if (stress)
      pair_loop_detail::loop<true>(std::index_sequence_for<Laws...>{}, scene, list, buf, laws...);
    else
      pair_loop_detail::loop<false>(std::index_sequence_for<Laws...>{}, scene, list, buf, laws...);
  }
}

// Applies the engaged laws among `laws`, in this order: each set of engaged laws has its own
// instantiation of the loop (2^L - 1 of them for L laws, times two for the stress).
template <PairLaw... Laws>
void apply_pair_laws(Scene& scene, NeighbourList& list, PairLoopBuffers& buf, bool stress,
                     const std::optional<Laws>&... laws) {
  if (stress)
    pair_loop_detail::run_engaged<true>(scene, list, buf, std::tuple<>{}, laws...);
  else
    pair_loop_detail::run_engaged<false>(scene, list, buf, std::tuple<>{}, laws...);
}

// The largest reach of the engaged laws (the neighbour list's gap_rel).
template <PairLaw... Laws>
double max_reach(const std::optional<Laws>&... laws) {
  return std::max({0.0, (laws ? law_reach(*laws) : 0.0)...});
}

}  // namespace densus
