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
#include "forces/squeeze_pair.hpp"

namespace densus {

// What the loop keeps between steps: per-thread force/torque/stress buffers (thread 0 writes
// straight into the particles) and the squeeze pairs of the last step (split mode).
struct PairLoopBuffers {
  std::vector<std::vector<Vec3>> f, t;
  std::vector<std::vector<Mat3>> sc, sl;
  std::vector<SqueezePair> squeeze_pairs;
  std::vector<std::vector<SqueezePair>> sq;  // per thread, concatenated in thread order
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
  // Threads pay off only for larger systems; small ones run on one thread.
  const int nthreads = n >= kMinParallel ? omp_get_max_threads() : 1;
  const auto un = static_cast<std::size_t>(n);
  buf.f.resize(static_cast<std::size_t>(nthreads));
  buf.t.resize(static_cast<std::size_t>(nthreads));
  if (Stress) {
    buf.sc.resize(static_cast<std::size_t>(nthreads));
    buf.sl.resize(static_cast<std::size_t>(nthreads));
  }
  const bool split = (lists_squeeze(laws_in) || ...);
  buf.sq.resize(static_cast<std::size_t>(nthreads));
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

  Mat3 wc_total = Mat3::Zero(), wl_total = Mat3::Zero();
  Index contacts_total = 0;

#pragma omp parallel num_threads(nthreads)
  {
    const int tid = omp_get_thread_num();
    const int team = omp_get_num_threads();
    const std::tuple<Laws...> laws{laws_in...};  // this thread's copies
    const PairStep step = step_shared;
    Vec3* f = p.f.data();
    Vec3* t = p.t.data();
    Mat3* sc = p.stress_contact.data();
    Mat3* sl = p.stress_lubrication.data();
    if (tid > 0) {
      auto& fb = buf.f[static_cast<std::size_t>(tid)];
      auto& tb = buf.t[static_cast<std::size_t>(tid)];
      fb.assign(un, Vec3::Zero());
      tb.assign(un, Vec3::Zero());
      f = fb.data();
      t = tb.data();
      if (Stress) {
        auto& scb = buf.sc[static_cast<std::size_t>(tid)];
        auto& slb = buf.sl[static_cast<std::size_t>(tid)];
        scb.assign(un, Mat3::Zero());
        slb.assign(un, Mat3::Zero());
        sc = scb.data();
        sl = slb.data();
      }
    }
    // This thread's squeeze list is filled in a local vector (its buffer moved in and out):
    // the vector headers in buf.sq share a cache line, and push_back on them from two
    // threads made the split pair loop slower on 2 threads than on 1 (false sharing).
    std::vector<SqueezePair> squeeze;
    squeeze.swap(buf.sq[static_cast<std::size_t>(tid)]);
    squeeze.clear();
    // sum over pairs of d (x) f_i (= -W, W = r_ij (x) F_ij with F_ij = -f_i)
    double wc[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, wl[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    Index contacts = 0;

#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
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
              f[j] -= out.f_i;
              if (law.torques()) {
                ti_sum += out.torque_i;
                t[j] += out.torque_j;
              }
              add_outer(L::kStress == StressPart::contact ? wc : wl, d, out.f_i);
              if constexpr (Stress) {
                Mat3* s = L::kStress == StressPart::contact ? sc : sl;
                const Mat3 half = 0.5 * d * out.f_i.transpose();
                s[i] += half;
                s[j] += half;
              }
            }(),
            ...);
      }
      f[i] += fi_sum;
      t[i] += ti_sum;
    }

#pragma omp critical
    {
      wc_total -= Eigen::Map<const Mat3>(wc);
      wl_total -= Eigen::Map<const Mat3>(wl);
      contacts_total += contacts;
    }
    if (split && team == 1) buf.squeeze_pairs.swap(squeeze);  // no copy; buffers keep capacity
    buf.sq[static_cast<std::size_t>(tid)].swap(squeeze);
    if (team > 1) {
#pragma omp barrier
      // The squeeze pairs of all threads in thread order, each thread copying its own part.
      if (split) {
#pragma omp single
        {
          std::size_t total = 0;
          for (const auto& b : buf.sq) total += b.size();
          buf.squeeze_pairs.resize(total);
        }
        std::size_t at = 0;
        for (int b = 0; b < tid; ++b) at += buf.sq[static_cast<std::size_t>(b)].size();
        const auto& mine = buf.sq[static_cast<std::size_t>(tid)];
        std::copy(mine.begin(), mine.end(),
                  buf.squeeze_pairs.begin() + static_cast<std::ptrdiff_t>(at));
      }
#pragma omp for schedule(static)
      for (Index i = 0; i < n; ++i) {
        for (int b = 1; b < team; ++b) {
          const auto ub = static_cast<std::size_t>(b);
          p.f[i] += buf.f[ub][static_cast<std::size_t>(i)];
          p.t[i] += buf.t[ub][static_cast<std::size_t>(i)];
          if (Stress) {
            p.stress_contact[i] += buf.sc[ub][static_cast<std::size_t>(i)];
            p.stress_lubrication[i] += buf.sl[ub][static_cast<std::size_t>(i)];
          }
        }
      }
    }
  }
  if (!split) buf.squeeze_pairs.clear();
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
