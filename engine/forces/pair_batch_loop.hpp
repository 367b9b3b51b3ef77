// The fused, vectorised pair loop (forces/pair_batch.hpp) for a compile-time list of pair laws:
// PairBatch::apply. The loop knows no law: it computes each pair's geometry once (PairLane),
// then calls each law's lane kernel (pair_law.hpp: the law's with_lane, or its force() in
// each lane through ScalarLane), and does the bookkeeping the laws share by their traits
// (stress part, contact count, history, squeeze list).
//
// Include this header where the loop is instantiated: pair_batch.cpp for PairForces' laws
// (compiled for vectorisation, with libmvec's logarithm), and where another list of laws is
// applied (PairLawEngine).
#pragma once

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/scene.hpp"
#include "forces/pair_batch.hpp"
#include "forces/pair_loop.hpp"

namespace densus {

namespace pair_batch_detail {

// A law without a lane kernel of its own: its force() in each lane (PairGeometry and
// PairSite made from the lane). It vectorises where the kernel has no branches; the torques
// it gives are taken as they are (the loop's general torque channels).
template <class L>
struct ScalarLane {
  static constexpr bool kForce = true;
  static constexpr bool kSqueeze = false;
  L law;
};

// A law's lane kernel as the loop holds it: the kernel and the law's traits and range.
template <class L, class Lane>
struct BoundLane {
  using Law = L;
  static constexpr bool kScalar = !requires(const L& l) {
    l.with_lane([](auto) {});
  };
  Lane lane;
  double reach_rel;  // the law's reach, units of a' (gap laws)
  bool outer;        // it reaches as far as the list's interaction range
};

template <class T>
struct IsBound : std::false_type {};

// The lanes of the laws, engaged or not: f(bound...) with the engaged laws' lanes, or false
// when one of them cannot be applied by the fused loop as it is set.
template <class F, class... Done>
bool with_lanes(F&& f, const std::tuple<Done...>& done) {
  if constexpr (sizeof...(Done) > 0) std::apply([&](const auto&... b) { f(b...); }, done);
  return true;
}

template <class F, class... Done, class First, class... Rest>
bool with_lanes(F&& f, const std::tuple<Done...>& done, const std::optional<First>& first,
                const std::optional<Rest>&... rest) {
  if (!first) return with_lanes(f, done, rest...);
  const double reach = law_reach(*first);
  if constexpr (requires { first->with_lane([](auto) {}); }) {
    bool ok = true;
    const bool can = first->with_lane([&](auto lane) {
      using B = BoundLane<First, decltype(lane)>;
      ok = with_lanes(f, std::tuple_cat(done, std::tuple<B>(B{lane, reach, false})), rest...);
    });
    return can && ok;
  } else {
    // Its force() in each lane: not for an integrator coupling (that needs a lane kernel).
    if (pair_loop_detail::lists_squeeze(*first) || !pair_loop_detail::applies_force(*first))
      return false;
    using B = BoundLane<First, ScalarLane<First>>;
    return with_lanes(
        f, std::tuple_cat(done, std::tuple<B>(B{ScalarLane<First>{*first}, reach, false})),
        rest...);
  }
}

// What a chunk of pairs leaves for the scatter (structure of arrays, per lane where needed).
template <std::size_t N>
struct ChunkOut {
  double dx[kPairChunk], dy[kPairChunk], dz[kPairChunk];  // d = r_j - r_i (minimum image)
  double f[N][3][kPairChunk];                             // each law's force on i
  double ax[kPairChunk], ay[kPairChunk], az[kPairChunk];  // n x g: torque_i = a_i arm
  double sx[kPairChunk], sy[kPairChunk], sz[kPairChunk];  // the history after this step
  double acted[N][kPairChunk];                            // 1 where the law acted (or in range)
  // The squeeze law's SqueezePair of each pair:
  double nx[kPairChunk], ny[kPairChunk], nz[kPairChunk], r[kPairChunk], zeta[kPairChunk],
      shift[kPairChunk];
  double ti[3][kPairChunk], tj[3][kPairChunk];  // torques of the scalar lanes
};

// What every chunk reads.
struct ChunkArgs {
  const ActivePairs* active;
  const double *x, *v, *w, *rad, *state;
  double lx, ly, lz, hx, hy, hz, offset, le_velocity;
  double gap_rel;  // the largest reach of the laws, units of a'
  LaneStep step;
  const PairStep* pair_step;  // for the scalar lanes
};

template <class... B>
inline constexpr bool kAnyScalar = (B::kScalar || ...);

// One chunk [q0, q0 + kPairChunk) of active pairs (the arrays are padded: the pairs past the
// end are computed and not used). Every quantity is computed for every pair and selected,
// never branched on, so the loop vectorises; what a select throws away may be infinite or NaN
// (a zero spring's direction) without harm: no floating-point traps are on. The trip count is
// a multiple of every vector width, so there is no scalar remainder loop: each pair goes
// through the same instructions wherever it sits in the list (the same rounding, the same log).
template <class... B, std::size_t... I>
[[gnu::always_inline]] inline void chunk_body(std::index_sequence<I...>, const ChunkArgs& c,
                                              std::size_t q0, const std::tuple<B...>& bound_in,
                                              ChunkOut<sizeof...(B)>& out) {
  constexpr int kGapLaws = ((B::Law::kRange == PairRange::gap ? 1 : 0) + ... + 0);
  const ActivePairs& a = *c.active;
  const std::int32_t* Ip = a.i.data() + q0;
  const std::int32_t* Jp = a.j.data() + q0;
  const std::int64_t* K = a.k.data() + q0;
  const double *x = c.x, *v = c.v, *w = c.w, *rad = c.rad, *state = c.state;
  // The parameters as values: a select between a struct member and 0 would be a masked load,
  // which the vectoriser does not do.
  const double lx = c.lx, ly = c.ly, lz = c.lz, hx = c.hx, hy = c.hy, hz = c.hz;
  const double offset = c.offset, le_velocity = c.le_velocity, h_out = c.gap_rel;
  const LaneStep st = c.step;
  const std::tuple<B...> bound = bound_in;
#pragma omp simd
  for (int p = 0; p < kPairChunk; ++p) {
    const std::int64_t i3 = 3 * static_cast<std::int64_t>(Ip[p]);
    const std::int64_t j3 = 3 * static_cast<std::int64_t>(Jp[p]);
    // Minimum image by conditional shifts (positions are wrapped: |d| < 2 L before them).
    double dx = x[j3] - x[i3], dy = x[j3 + 1] - x[i3 + 1], dz = x[j3 + 2] - x[i3 + 2];
    const double ky = (dy > hy ? 1.0 : 0.0) - (dy < -hy ? 1.0 : 0.0);
    dy -= ky * ly;
    dx -= ky * offset;
    dx += (dx < -hx ? lx : 0.0) - (dx > hx ? lx : 0.0);
    dx += (dx < -hx ? lx : 0.0) - (dx > hx ? lx : 0.0);
    dz += (dz < -hz ? lz : 0.0) - (dz > hz ? lz : 0.0);
    // The pair's constants from its radii (computed, not stored: at large N the pair arrays
    // stream from memory, the radii are gathered anyway).
    const double ai = rad[Ip[p]], aj = rad[Jp[p]];
    const double a_min = ai < aj ? ai : aj, sum = ai + aj, prod = ai * aj;
    const double reach = sum + h_out * a_min;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const bool in = r2 < reach * reach;
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
    const double h = r - sum;

    // Relative velocity of j's surface w.r.t. i's at the contact point (pair_geometry.hpp).
    const double ox = ai * w[i3] + aj * w[j3], oy = ai * w[i3 + 1] + aj * w[j3 + 1],
                 oz = ai * w[i3 + 2] + aj * w[j3 + 2];
    const double ux = v[j3] - v[i3] - ky * le_velocity - (oy * nz - oz * ny);
    const double uy = v[j3 + 1] - v[i3 + 1] - (oz * nx - ox * nz);
    const double uz = v[j3 + 2] - v[i3 + 2] - (ox * ny - oy * nx);
    const double vn = ux * nx + uy * ny + uz * nz;
    const double vtx = ux - vn * nx, vty = uy - vn * ny, vtz = uz - vn * nz;
    const PairLane g{nx, ny, nz, r, h, ai, aj, a_min, sum, prod, vn, vtx, vty, vtz, ky};
    // The history law's history, read before any store to `out` (which the compiler must
    // otherwise assume it may alias).
    double sx = 0, sy = 0, sz = 0;
    if constexpr ((B::Law::kHistory || ...)) {
      const std::int64_t k3 = 3 * K[p];
      sx = state[k3];
      sy = state[k3 + 1];
      sz = state[k3 + 2];
    }

    // The laws in list order: their kernels, then the sums of their contact-point forces.
    double gx = 0, gy = 0, gz = 0;
    (
        [&]() DENSUS_INLINE_LAMBDA {
          using Bd = std::tuple_element_t<I, std::tuple<B...>>;
          using L = typename Bd::Law;
          const Bd& b = std::get<I>(bound);
          bool in_law;
          if constexpr (L::kRange == PairRange::touching)
            in_law = in & (h < 0);
          else if constexpr (kGapLaws == 1)
            in_law = in;
          else
            in_law = in & (b.outer | (h < b.reach_rel * a_min));
          LaneForce lf{};
          double acted;
          if constexpr (Bd::kScalar) {
            PairGeometry pg;
            pg.n = Vec3(nx, ny, nz);
            pg.r = r;
            pg.h = h;
            pg.ai = ai;
            pg.aj = aj;
            pg.a_min = a_min;
            pg.vn = vn;
            pg.vt = Vec3(vtx, vty, vtz);
            const Vec3 d(dx, dy, dz), xi(x[i3], x[i3 + 1], x[i3 + 2]);
            const PairSite site{Ip[p], Jp[p], K[p], d, ky, xi, *c.pair_step};
            PairForce pf;
            bool did;
            if constexpr (L::kHistory) {
              Vec3 hist(sx, sy, sz);
              did = b.lane.law.force(pg, site, hist, pf);
              out.sx[p] = in_law ? hist.x() : 0.0;
              out.sy[p] = in_law ? hist.y() : 0.0;
              out.sz[p] = in_law ? hist.z() : 0.0;
            } else {
              did = b.lane.law.force(pg, site, pf);
            }
            const bool use = in_law && did;
            const bool tq = use && b.lane.law.torques();
            lf.fx = use ? pf.f_i.x() : 0.0;
            lf.fy = use ? pf.f_i.y() : 0.0;
            lf.fz = use ? pf.f_i.z() : 0.0;
            for (int e = 0; e < 3; ++e) {
              out.ti[e][p] += tq ? pf.torque_i[e] : 0.0;
              out.tj[e][p] += tq ? pf.torque_j[e] : 0.0;
            }
            acted = use ? 1.0 : 0.0;
            if constexpr (requires { b.lane.law.forget(K[p], *c.pair_step); })
              acted = in_law ? acted : -1.0;  // out of range: forgotten in the scatter
          } else {
            if constexpr (L::kHistory) {
              acted = b.lane(g, st, in_law, sx, sy, sz, lf);
              out.sx[p] = sx;
              out.sy[p] = sy;
              out.sz[p] = sz;
            } else {
              acted = b.lane(g, st, in_law, lf);
            }
            if constexpr (I == 0) {
              gx = lf.gx;
              gy = lf.gy;
              gz = lf.gz;
            } else {
              gx += lf.gx;
              gy += lf.gy;
              gz += lf.gz;
            }
            if constexpr (std::remove_cvref_t<decltype(b.lane)>::kSqueeze) {
              out.nx[p] = nx;
              out.ny[p] = ny;
              out.nz[p] = nz;
              out.r[p] = r;
              out.zeta[p] = lf.zeta;
              out.shift[p] = lf.shift;
            }
          }
          // (stored only where the scatter reads it)
          if constexpr (L::kContact || Bd::kScalar ||
                        std::remove_cvref_t<decltype(b.lane)>::kSqueeze)
            out.acted[I][p] = acted;
          else
            (void)acted;
          if constexpr (std::remove_cvref_t<decltype(b.lane)>::kForce) {
            out.f[I][0][p] = lf.fx;
            out.f[I][1][p] = lf.fy;
            out.f[I][2][p] = lf.fz;
          }
        }(),
        ...);
    out.dx[p] = dx;
    out.dy[p] = dy;
    out.dz[p] = dz;
    out.ax[p] = ny * gz - nz * gy;
    out.ay[p] = nz * gx - nx * gz;
    out.az[p] = nx * gy - ny * gx;
  }
}

// One clone per vector width, picked at load time for the CPU it runs on.
template <class... B>
[[gnu::target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")]] void chunk(
    const ChunkArgs& c, std::size_t q0, const std::tuple<B...>& bound,
    ChunkOut<sizeof...(B)>& out) {
  if constexpr (kAnyScalar<B...>)
    for (int e = 0; e < 3; ++e) {
      std::fill(out.ti[e], out.ti[e] + kPairChunk, 0.0);
      std::fill(out.tj[e], out.tj[e] + kPairChunk, 0.0);
    }
  chunk_body(std::index_sequence_for<B...>{}, c, q0, bound, out);
}

// What one range of pairs needs besides the chunk's arguments: its pairs [lo, hi), the
// particle arrays it writes, and (Outside) where its partners' forces go.
struct RangeJob {
  ChunkArgs c;
  double* state;  // the history, in neighbour-list order
  double *impulse, *impulse_before;
  Vec3 *f, *t;                  // the particles' forces and torques
  const std::int32_t* dst;      // per pair: j, or -1 - slot (Outside)
  Vec3 *f_outside, *t_outside;  // the range's slots (Outside)
  std::size_t lo, hi;
};

// The pairs of a contiguous range of particles i, as the generic loop takes them. Every sum
// runs in pair order with the out-of-range pairs adding exact zeros: so the result does not
// depend on which pairs the active list holds (a run resumed from a checkpoint, whose lists
// are built afresh, continues bit for bit). sum: contact virial (9), lubrication virial (9),
// contacts. Outside: some partners lie in other ranges; their forces go to the range's slots.
// A plain function with its arguments in locals: in the threaded region's closure they would
// be reloaded after every store.
template <bool Outside, class... B, std::size_t... I>
void pairs_of_range(std::index_sequence<I...>, const RangeJob& job, const std::tuple<B...>& bound,
                    std::vector<SqueezePair>& squeeze, double* sum) {
  constexpr bool kHistory = (B::Law::kHistory || ...);
  constexpr bool kScalar = kAnyScalar<B...>;
  const ChunkArgs c = job.c;
  const ActivePairs& active = *c.active;
  const double* rad = c.rad;
  double* const state = job.state;
  Vec3* const f = job.f;
  Vec3* const t = job.t;
  const std::int32_t* const dst = job.dst;
  Vec3* const fo = job.f_outside;
  Vec3* const to = job.t_outside;
  const std::size_t lo = job.lo, hi = job.hi;
  const std::int32_t* Ip = active.i.data();
  const std::int32_t* Jp = active.j.data();
  const std::int64_t* K = active.k.data();
  double wc[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, wl[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double contacts = 0;
  ChunkOut<sizeof...(B)> out;
  std::size_t cur = lo < hi ? static_cast<std::size_t>(Ip[lo]) : 0;
  Vec3 f_cur = Vec3::Zero(), arm_cur = Vec3::Zero();  // i's sums while i does not change
  Vec3 t_cur = Vec3::Zero();                          // (the scalar lanes' torques on i)
  for (std::size_t q0 = lo; q0 < hi; q0 += kPairChunk) {
    const int m = static_cast<int>(std::min<std::size_t>(kPairChunk, hi - q0));
    chunk(c, q0, bound, out);
    // Scatter: forces and torques to the particles, history to the neighbour list.
    for (int q = 0; q < m; ++q) {
      const std::size_t s = q0 + static_cast<std::size_t>(q);
      const auto a = static_cast<std::size_t>(Ip[s]), b = static_cast<std::size_t>(Jp[s]);
      if (a != cur) {
        f[cur] += f_cur;
        t[cur] += rad[cur] * arm_cur;
        if constexpr (kScalar) t[cur] += t_cur;
        f_cur.setZero();
        arm_cur.setZero();
        t_cur.setZero();
        cur = a;
      }
      const double d[3] = {out.dx[q], out.dy[q], out.dz[q]};
      Vec3 fq;
      (
          [&]() DENSUS_INLINE_LAMBDA {
            using Bd = std::tuple_element_t<I, std::tuple<B...>>;
            using L = typename Bd::Law;
            if constexpr (L::kContact) {
              if constexpr (Bd::kScalar)  // -1: out of range, forgotten below
                contacts += out.acted[I][q] > 0 ? out.acted[I][q] : 0.0;
              else
                contacts += out.acted[I][q];
            }
            if constexpr (decltype(Bd::lane)::kForce) {
              const double fl[3] = {out.f[I][0][q], out.f[I][1][q], out.f[I][2][q]};
              double* wp = L::kStress == StressPart::contact ? wc : wl;
              for (int r = 0; r < 3; ++r)
                for (int cc = 0; cc < 3; ++cc) wp[3 * r + cc] += d[r] * fl[cc];
              constexpr bool kFirst = [] {
                std::size_t k = 0;
                for (bool force : {decltype(B::lane)::kForce...}) {
                  if (force) return k == I;
                  ++k;
                }
                return false;
              }();
              if constexpr (kFirst)
                fq = Vec3(fl[0], fl[1], fl[2]);
              else
                fq = Vec3(fq[0] + fl[0], fq[1] + fl[1], fq[2] + fl[2]);
            }
            if constexpr (Bd::kScalar) {
              if constexpr (requires { std::get<I>(bound).lane.law.forget(K[s], *c.pair_step); })
                if (out.acted[I][q] < 0) std::get<I>(bound).lane.law.forget(K[s], *c.pair_step);
            }
          }(),
          ...);
      constexpr bool kAnyForce = (decltype(B::lane)::kForce || ...);
      if constexpr (!kAnyForce) fq.setZero();
      const Vec3 arm(out.ax[q], out.ay[q], out.az[q]);
      f_cur += fq;
      arm_cur += arm;
      if constexpr (Outside) {
        const std::int32_t to_j = dst[s];
        Vec3& fj = to_j >= 0 ? f[to_j] : fo[-1 - to_j];
        Vec3& tj = to_j >= 0 ? t[to_j] : to[-1 - to_j];
        fj -= fq;
        tj += rad[b] * arm;
        if constexpr (kScalar) tj += Vec3(out.tj[0][q], out.tj[1][q], out.tj[2][q]);
      } else {
        f[b] -= fq;
        t[b] += rad[b] * arm;
        if constexpr (kScalar) t[b] += Vec3(out.tj[0][q], out.tj[1][q], out.tj[2][q]);
      }
      if constexpr (kScalar) t_cur += Vec3(out.ti[0][q], out.ti[1][q], out.ti[2][q]);
      if constexpr (kHistory) {
        double* sp = state + 3 * K[s];
        sp[0] = out.sx[q];
        sp[1] = out.sy[q];
        sp[2] = out.sz[q];
      }
      // The squeeze list last (a push_back may call out: nothing of this pair is left to keep).
      (
          [&]() DENSUS_INLINE_LAMBDA {
            using Bd = std::tuple_element_t<I, std::tuple<B...>>;
            if constexpr (decltype(Bd::lane)::kSqueeze) {
              if (out.acted[I][q] != 0) {
                squeeze.push_back(SqueezePair{Ip[s], Jp[s], K[s],
                                              Vec3(out.nx[q], out.ny[q], out.nz[q]), out.r[q],
                                              out.zeta[q], out.shift[q]});
              } else {  // out of range: no warm start later
                job.impulse[K[s]] = 0;
                job.impulse_before[K[s]] = 0;
              }
            }
          }(),
          ...);
    }
  }
  if (lo < hi) {
    f[cur] += f_cur;
    t[cur] += rad[cur] * arm_cur;
    if constexpr (kScalar) t[cur] += t_cur;
  }
  for (int e = 0; e < 9; ++e) {
    sum[e] = wc[e];
    sum[9 + e] = wl[e];
  }
  sum[18] = contacts;
}

}  // namespace pair_batch_detail

// PairForces' laws: instantiated once, in pair_batch.cpp (its compile options, libmvec's log).
extern template void PairBatch::apply(Scene&, NeighbourList&, PairLoopBuffers&,
                                      const std::optional<LubricationLaw>&,
                                      const std::optional<HookeanContactLaw>&);

template <PairLaw... Laws>
bool PairBatch::can_apply(const std::optional<Laws>&... laws) {
  return ((laws.has_value()) || ...) &&
         pair_batch_detail::with_lanes([](const auto&...) {}, std::tuple<>{}, laws...);
}

template <PairLaw... Laws>
void PairBatch::apply(Scene& scene, NeighbourList& list, PairLoopBuffers& buf,
                      const std::optional<Laws>&... laws) {
  using namespace pair_batch_detail;
  const double gap_rel = max_reach(laws...);
  // Rebuilds the neighbour list too when it is due (so the engine does not test it again).
  active_.update(list, scene.particles, scene.box, gap_rel);
  const bool split = ((laws && pair_loop_detail::lists_squeeze(*laws)) || ...);
  // Split: the loop replaces the list (resized, not cleared: a resize to about the last
  // step's length initialises only what it adds).
  if (!split || active_.size() == 0) buf.squeeze_pairs.clear();
  Particles& p = scene.particles;
  const Box& box = scene.box;
  const PairStep pair_step{scene.dt(), &scene.flow(), box.le_velocity(), list.pair_impulse().data(),
                           list.pair_impulse_before().data()};
  ChunkArgs c{};
  c.active = &active_;
  // Vec3 is three packed doubles: the kernel reads the particle arrays as flat arrays.
  c.x = reinterpret_cast<const double*>(p.x.data());
  c.v = reinterpret_cast<const double*>(p.v.data());
  c.w = reinterpret_cast<const double*>(p.w.data());
  c.rad = p.radius.data();
  c.state = reinterpret_cast<const double*>(list.pair_state().data());
  c.lx = box.edges().x();
  c.ly = box.edges().y();
  c.lz = box.edges().z();
  c.hx = 0.5 * c.lx;
  c.hy = 0.5 * c.ly;
  c.hz = 0.5 * c.lz;
  c.offset = box.le_offset();
  c.le_velocity = box.le_velocity();
  c.gap_rel = gap_rel;
  c.step = LaneStep{scene.dt(), box.le_velocity()};
  c.pair_step = &pair_step;
  const Index n = p.size();
  if (active_.size() == 0) return;
  const int ranges = n >= kMinParallel ? omp_get_max_threads() : 1;
  split_for(ranges, n);
  const auto R = static_cast<std::size_t>(ranges);
  // Per range: the forces and torques on its outside partners, its virials and contacts, and
  // (split) its squeeze pairs; combined in range order below, so that the sums do not depend
  // on the threads' timing.
  buf.f.resize(R);
  buf.t.resize(R);
  buf.sq.resize(R);
  for (std::size_t r = 0; r < R; ++r) {
    buf.f[r].assign(split_.outside[r].size(), Vec3::Zero());
    buf.t[r].assign(split_.outside[r].size(), Vec3::Zero());
  }
  std::vector<std::array<double, 19>> sums(R);  // virial contact (9), lubrication (9), contacts
  RangeJob job{};
  job.c = c;
  job.state = reinterpret_cast<double*>(list.pair_state().data());
  job.impulse = list.pair_impulse().data();
  job.impulse_before = list.pair_impulse_before().data();
  job.f = p.f.data();
  job.t = p.t.data();
  job.dst = split_.dst.data();
  Vec3* const f = p.f.data();
  Vec3* const t = p.t.data();

  with_lanes(
      [&](const auto&... bound_lanes) {
        // Each gap law that reaches as far as the list tests the list's range.
        const auto bound = std::make_tuple([&](auto b) {
          b.outer = b.reach_rel >= gap_rel;
          return b;
        }(bound_lanes)...);
#pragma omp parallel num_threads(ranges) if (ranges > 1)
        {
          const auto tid = static_cast<std::size_t>(omp_get_thread_num());
          const auto team = static_cast<std::size_t>(omp_get_num_threads());
          for (std::size_t rr = tid; rr < R; rr += team) {
            RangeJob mine = job;
            mine.lo = split_.begin[rr];
            mine.hi = split_.begin[rr + 1];
            mine.f_outside = buf.f[rr].data();
            mine.t_outside = buf.t[rr].data();
            // Split: this range's squeeze pairs, in pair order (a local vector: see
            // pair_loop.hpp).
            std::vector<SqueezePair> squeeze;
            if (split) {
              squeeze.swap(buf.sq[rr]);
              squeeze.clear();
            }
            const auto seq = std::index_sequence_for<decltype(bound_lanes)...>{};
            R > 1 ? pairs_of_range<true>(seq, mine, bound, squeeze, sums[rr].data())
                  : pairs_of_range<false>(seq, mine, bound, squeeze, sums[rr].data());
            if (split) buf.sq[rr].swap(squeeze);
          }
          if (R > 1) {
        // Each range adds what the other ranges left for its particles, in range order.
#pragma omp barrier
            // and copies its squeeze pairs into place (the order of the pairs)
            if (split) buf.join_squeeze_pairs(tid, team);
            for (std::size_t o = tid; o < R; o += team) {
              split_.add_outside(o, f, buf.f);
              split_.add_outside(o, t, buf.t);
            }
          }
        }
      },
      std::tuple<>{}, laws...);
  // One range: its squeeze pairs are the list (no copy, 64 bytes a pair; both keep capacity).
  if (split && R == 1) buf.squeeze_pairs.swap(buf.sq[0]);
  Mat3 wc_total = Mat3::Zero(), wl_total = Mat3::Zero();
  double contacts_total = 0;
  for (const auto& sum : sums) {
    wc_total -= Eigen::Map<const Mat3>(sum.data());
    wl_total -= Eigen::Map<const Mat3>(sum.data() + 9);
    contacts_total += sum[18];
  }
  scene.sums.virial_contact += wc_total;
  scene.sums.virial_lubrication += wl_total;
  scene.sums.contacts += static_cast<Index>(contacts_total);
}

}  // namespace densus
