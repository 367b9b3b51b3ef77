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

namespace densus {

namespace {

// Pairs per chunk: the chunk's outputs (9 doubles per pair) stay in the L1 cache between the
// vector pass and the scatter.
constexpr int kChunk = 128;

struct KernelParams {
  double lx, ly, lz, hx, hy, hz, offset, le_velocity;
  double dt;
  double lub;      // 1 with lubrication, 0 without
  double eta;      // viscosity (lubrication)
  double h_out;    // lubrication reach, units of a' (0 without lubrication)
  double h_c;      // gap floor, units of a' (1 without lubrication: any positive floor keeps
                   // the unused h_eff away from 0, 0/0)
  double contact;  // 1 with contact, 0 without
  double k_n, k_t, mu_p;
  double friction;  // 1 with a tangential spring (mu_p > 0 and k_t > 0), else 0
};

struct ChunkOut {
  double dx[kChunk], dy[kChunk], dz[kChunk];     // d = r_j - r_i (minimum image)
  double fcx[kChunk], fcy[kChunk], fcz[kChunk];  // contact force on i (j gets minus it)
  double flx[kChunk], fly[kChunk], flz[kChunk];  // lubrication force on i
  double ax[kChunk], ay[kChunk], az[kChunk];     // n x (tangential force): torque_i = a_i arm
  double sx[kChunk], sy[kChunk], sz[kChunk];     // the spring after this step
  double touch[kChunk];                          // 1 for a pair in contact, else 0
  // Split squeeze only (the SqueezePair of each pair in range):
  double nx[kChunk], ny[kChunk], nz[kChunk], r[kChunk], zeta[kChunk], shift[kChunk];
  double in[kChunk];  // 1 within interaction range, else 0
};

// One chunk [q0, q0 + kChunk) of active pairs (the arrays are padded: the pairs past the end
// are computed and not used). Every quantity is computed for every pair and selected, never
// branched on, so the loop vectorises; what a select throws away may be infinite or NaN (a
// zero spring's direction) without harm: no floating-point traps are on. The trip count is a
// multiple of every vector width, so there is no scalar remainder loop: each pair goes through
// the same instructions wherever it sits in the list (the same rounding, the same log).
template <bool Log, bool Split>
[[gnu::always_inline]] inline void chunk_body(const ActivePairs& a, std::size_t q0, const double* x,
                                              const double* v, const double* w, const double* rad,
                                              const double* state, const KernelParams& kp,
                                              ChunkOut& out) {
  const std::int32_t* I = a.i.data() + q0;
  const std::int32_t* J = a.j.data() + q0;
  const std::int64_t* K = a.k.data() + q0;
  // The parameters as values: a select between a struct member and 0 would be a masked load,
  // which the vectoriser does not do.
  const double lx = kp.lx, ly = kp.ly, lz = kp.lz, hx = kp.hx, hy = kp.hy, hz = kp.hz;
  const double offset = kp.offset, le_velocity = kp.le_velocity, dt = kp.dt, lub = kp.lub;
  const double six_pi_eta = 6 * pi * kp.eta, h_out = kp.h_out, h_c = kp.h_c;
  const double contact = kp.contact, k_n = kp.k_n, k_t = kp.k_t, mu_p = kp.mu_p;
  const double friction = kp.friction;
#pragma omp simd
  for (int p = 0; p < kChunk; ++p) {
    const std::int64_t i3 = 3 * static_cast<std::int64_t>(I[p]);
    const std::int64_t j3 = 3 * static_cast<std::int64_t>(J[p]);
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
    const double ai = rad[I[p]], aj = rad[J[p]];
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

    // Lubrication (SPEC §3.2): squeeze along n, and the log term along v_t.
    const double floor = h_c * a_min;
    const double h_eff = h > floor ? h : floor;
    // squeeze_coefficient (forces/lubrication.hpp), the same operations in the same order
    const double zeta = lub * (six_pi_eta * prod * prod / (sum * sum * h_eff));
    // Split: the squeeze is left to the splitting integrator (its SqueezePair below).
    const double squeeze = (in && !Split) ? zeta * vn : 0.0;
    double tlx = 0, tly = 0, tlz = 0;
    if constexpr (Log) {
      // shear_log_shape (forces/lubrication.hpp) times ln(a'/h_eff)
      const double shape =
          six_pi_eta * 4 * ai * aj * (2 * ai * ai + ai * aj + 2 * aj * aj) / (15 * sum * sum * sum);
      const double c_all = lub * shape * std::log(a_min / h_eff);
      const double c = in ? c_all : 0.0;
      tlx = c * vtx;
      tly = c * vty;
      tlz = c * vtz;
    }
    const double flx = squeeze * nx + tlx, fly = squeeze * ny + tly, flz = squeeze * nz + tlz;

    // Hookean contact (SPEC §3.3, forces/hookean_contact.hpp, step by step).
    const bool touch = in & (h < 0) & (contact > 0);
    const double delta = -h;
    const double fn = touch ? -k_n * delta : 0.0;
    const std::int64_t k3 = 3 * K[p];
    double sx = state[k3], sy = state[k3 + 1], sz = state[k3 + 2];
    const double len2 = sx * sx + sy * sy + sz * sz;
    const double sn = sx * nx + sy * ny + sz * nz;
    sx -= sn * nx;
    sy -= sn * ny;
    sz -= sn * nz;
    const double now2 = sx * sx + sy * sy + sz * sz;
    const double keep_all = std::sqrt(len2 / (now2 > 0 ? now2 : 1.0));
    const double keep = now2 > 0 ? keep_all : 1.0;
    sx = sx * keep + vtx * dt;
    sy = sy * keep + vty * dt;
    sz = sz * keep + vtz * dt;
    const double cap = mu_p * k_n * delta;
    const double ft_norm = k_t * std::sqrt(sx * sx + sy * sy + sz * sz);
    const double slide_all = cap / (ft_norm > 0 ? ft_norm : 1.0);
    const double slide = ft_norm > cap ? slide_all : 1.0;
    const double spring = (touch & (friction > 0)) ? slide : 0.0;
    sx *= spring;
    sy *= spring;
    sz *= spring;
    const double tcx = k_t * sx, tcy = k_t * sy, tcz = k_t * sz;
    const double fcx = fn * nx + tcx, fcy = fn * ny + tcy, fcz = fn * nz + tcz;
    out.touch[p] = touch ? 1.0 : 0.0;

    out.dx[p] = dx;
    out.dy[p] = dy;
    out.dz[p] = dz;
    out.fcx[p] = fcx;
    out.fcy[p] = fcy;
    out.fcz[p] = fcz;
    if constexpr (!Split || Log) {  // split without the log term: no lubrication force here
      out.flx[p] = flx;
      out.fly[p] = fly;
      out.flz[p] = flz;
    }
    const double gx = tlx + tcx, gy = tly + tcy, gz = tlz + tcz;  // tangential force
    out.ax[p] = ny * gz - nz * gy;
    out.ay[p] = nz * gx - nx * gz;
    out.az[p] = nx * gy - ny * gx;
    out.sx[p] = sx;
    out.sy[p] = sy;
    out.sz[p] = sz;
    if constexpr (Split) {
      out.nx[p] = nx;
      out.ny[p] = ny;
      out.nz[p] = nz;
      out.r[p] = r;
      out.zeta[p] = zeta;
      out.shift[p] = -ky * le_velocity * nx;  // j's image velocity along n
      out.in[p] = in ? 1.0 : 0.0;
    }
  }
}

// One clone per vector width, picked at load time for the CPU it runs on; one kernel per
// case (log term on/off, squeeze explicit/split).
[[gnu::target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")]] void chunk_explicit(
    const ActivePairs& a, std::size_t q0, const double* x, const double* v, const double* w,
    const double* rad, const double* state, const KernelParams& kp, ChunkOut& out) {
  chunk_body<false, false>(a, q0, x, v, w, rad, state, kp, out);
}

[[gnu::target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")]] void chunk_explicit_log(
    const ActivePairs& a, std::size_t q0, const double* x, const double* v, const double* w,
    const double* rad, const double* state, const KernelParams& kp, ChunkOut& out) {
  chunk_body<true, false>(a, q0, x, v, w, rad, state, kp, out);
}

[[gnu::target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")]] void chunk_split(
    const ActivePairs& a, std::size_t q0, const double* x, const double* v, const double* w,
    const double* rad, const double* state, const KernelParams& kp, ChunkOut& out) {
  chunk_body<false, true>(a, q0, x, v, w, rad, state, kp, out);
}

[[gnu::target_clones("default", "arch=x86-64-v3", "arch=x86-64-v4")]] void chunk_split_log(
    const ActivePairs& a, std::size_t q0, const double* x, const double* v, const double* w,
    const double* rad, const double* state, const KernelParams& kp, ChunkOut& out) {
  chunk_body<true, true>(a, q0, x, v, w, rad, state, kp, out);
}

using ChunkKernel = void (*)(const ActivePairs&, std::size_t, const double*, const double*,
                             const double*, const double*, const double*, const KernelParams&,
                             ChunkOut&);

// What one range of pairs needs: its pairs [lo, hi), the particle arrays it reads and writes,
// and (Outside) where its partners' forces go.
struct RangeJob {
  ChunkKernel kernel;
  const ActivePairs* active;
  KernelParams kp;
  const double *x, *v, *w, *rad;
  double* state;  // springs, in neighbour-list order
  double *impulse, *impulse_before;
  Vec3 *f, *t;                  // the particles' forces and torques
  const std::int32_t* dst;      // per pair: j, or -1 - slot (Outside)
  Vec3 *f_outside, *t_outside;  // the range's slots (Outside)
  bool springs;
  std::size_t lo, hi;
};

// The pairs of a contiguous range of particles i, as the generic loop takes them. Every sum
// runs in pair order with the out-of-range pairs adding exact zeros: so the result does not
// depend on which pairs the active list holds (a run resumed from a checkpoint, whose lists
// are built afresh, continues bit for bit). sum: contact virial (9), lubrication virial (9),
// contacts. Outside: some partners lie in other ranges; their forces go to the range's slots.
// Lub: the kernel computed a lubrication force (not so for the split squeeze without the log
// term, whose lubrication is all in the splitting integrator). A plain function with its
// arguments in locals: in the threaded region's closure they would be reloaded after every
// store.
template <bool Split, bool Outside, bool Lub>
void pairs_of_range(const RangeJob& job, std::vector<SqueezePair>& squeeze, double* sum) {
  const ChunkKernel kernel = job.kernel;
  const ActivePairs& active = *job.active;
  const KernelParams kp = job.kp;
  const double *x = job.x, *v = job.v, *w = job.w, *rad = job.rad;
  double* const state = job.state;
  Vec3* const f = job.f;
  Vec3* const t = job.t;
  const std::int32_t* const dst = job.dst;
  Vec3* const fo = job.f_outside;
  Vec3* const to = job.t_outside;
  const bool springs = job.springs;
  const std::size_t lo = job.lo, hi = job.hi;
  const std::int32_t* I = active.i.data();
  const std::int32_t* J = active.j.data();
  const std::int64_t* K = active.k.data();
  double wc[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, wl[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  double contacts = 0;
  ChunkOut out;
  std::size_t cur = lo < hi ? static_cast<std::size_t>(I[lo]) : 0;
  Vec3 f_cur = Vec3::Zero(), arm_cur = Vec3::Zero();  // i's sums while i does not change
  for (std::size_t q0 = lo; q0 < hi; q0 += kChunk) {
    const int m = static_cast<int>(std::min<std::size_t>(kChunk, hi - q0));
    kernel(active, q0, x, v, w, rad, state, kp, out);
    // Scatter: forces and torques to the particles, springs to the neighbour list.
    for (int q = 0; q < m; ++q) {
      const std::size_t s = q0 + static_cast<std::size_t>(q);
      const auto a = static_cast<std::size_t>(I[s]), b = static_cast<std::size_t>(J[s]);
      if (a != cur) {
        f[cur] += f_cur;
        t[cur] += rad[cur] * arm_cur;
        f_cur.setZero();
        arm_cur.setZero();
        cur = a;
      }
      contacts += out.touch[q];
      const double d[3] = {out.dx[q], out.dy[q], out.dz[q]};
      const double fc[3] = {out.fcx[q], out.fcy[q], out.fcz[q]};
      Vec3 fq(fc[0], fc[1], fc[2]);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) wc[3 * r + c] += d[r] * fc[c];
      if constexpr (Lub) {
        const double fl[3] = {out.flx[q], out.fly[q], out.flz[q]};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) wl[3 * r + c] += d[r] * fl[c];
        fq = Vec3(fl[0] + fc[0], fl[1] + fc[1], fl[2] + fc[2]);
      }
      const Vec3 arm(out.ax[q], out.ay[q], out.az[q]);
      f_cur += fq;
      arm_cur += arm;
      if constexpr (Outside) {
        const std::int32_t to_j = dst[s];
        Vec3& fj = to_j >= 0 ? f[to_j] : fo[-1 - to_j];
        Vec3& tj = to_j >= 0 ? t[to_j] : to[-1 - to_j];
        fj -= fq;
        tj += rad[b] * arm;
      } else {
        f[b] -= fq;
        t[b] += rad[b] * arm;
      }
      if (springs) {  // without the contact law the history is left as it is
        double* sp = state + 3 * K[s];
        sp[0] = out.sx[q];
        sp[1] = out.sy[q];
        sp[2] = out.sz[q];
      }
      if constexpr (Split) {
        if (out.in[q] != 0) {
          squeeze.push_back(SqueezePair{I[s], J[s], K[s], Vec3(out.nx[q], out.ny[q], out.nz[q]),
                                        out.r[q], out.zeta[q], out.shift[q]});
        } else {  // out of range: no warm start later
          job.impulse[K[s]] = 0;
          job.impulse_before[K[s]] = 0;
        }
      }
    }
  }
  if (lo < hi) {
    f[cur] += f_cur;
    t[cur] += rad[cur] * arm_cur;
  }
  for (int c = 0; c < 9; ++c) {
    sum[c] = wc[c];
    sum[9 + c] = wl[c];
  }
  sum[18] = contacts;
}

// pairs_of_range with its compile-time cases picked: outside partners (more than one range),
// a lubrication force in the kernel's output (lub).
template <bool Split>
void pairs_of_range_as(const RangeJob& job, bool outside, bool lub,
                       std::vector<SqueezePair>& squeeze, double* sum) {
  if constexpr (Split) {
    if (!lub) {
      outside ? pairs_of_range<true, true, false>(job, squeeze, sum)
              : pairs_of_range<true, false, false>(job, squeeze, sum);
      return;
    }
  }
  outside ? pairs_of_range<Split, true, true>(job, squeeze, sum)
          : pairs_of_range<Split, false, true>(job, squeeze, sum);
}

}  // namespace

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

bool ActivePairs::update(NeighbourList& list, const Particles& p, const Box& box,
                         const std::optional<LubricationParams>& lub) {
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
  build(list, p, box, lub);
  return true;
}

void ActivePairs::build(const NeighbourList& list, const Particles& p, const Box& box,
                        const std::optional<LubricationParams>& lub) {
  const double gap_rel = lub ? lub->h_out : 0.0;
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
      // Resized, not cleared: only what grows is initialised. kChunk padding pairs follow.
      for (auto* v : {&i, &j}) v->resize(total + kChunk);
      k.resize(total + kChunk);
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
  for (std::size_t q = count_; q < count_ + kChunk; ++q) {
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

PairBatch::PairBatch(std::optional<LubricationParams> lub, std::optional<ContactParams> contact,
                     double margin)
    : lub_(lub), contact_(contact), active_(margin) {}

bool PairBatch::handles(const Scene& scene) const {
  return !(lub_ && lub_->ambient_strain) && !scene.particle_stress_requested() &&
         (lub_ || contact_);
}

void PairBatch::apply(Scene& scene, NeighbourList& list, PairLoopBuffers& buf, bool split_squeeze) {
  // Rebuilds the neighbour list too when it is due (so PairForces does not test it again).
  active_.update(list, scene.particles, scene.box, lub_);
  const bool log = lub_ && lub_->log_term;
  const bool split = split_squeeze && lub_;
  // Split: run() replaces the list (resized, not cleared: a resize to about the last step's
  // length initialises only what it adds).
  if (!split || active_.size() == 0) buf.squeeze_pairs.clear();
  split ? run<true>(scene, list, log, buf) : run<false>(scene, list, log, buf);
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

template <bool Split>
void PairBatch::run(Scene& scene, NeighbourList& list, bool log, PairLoopBuffers& buf) {
  const ChunkKernel kernel =
      Split ? (log ? chunk_split_log : chunk_split) : (log ? chunk_explicit_log : chunk_explicit);
  Particles& p = scene.particles;
  const Box& box = scene.box;
  KernelParams kp{};
  kp.lx = box.edges().x();
  kp.ly = box.edges().y();
  kp.lz = box.edges().z();
  kp.hx = 0.5 * kp.lx;
  kp.hy = 0.5 * kp.ly;
  kp.hz = 0.5 * kp.lz;
  kp.offset = box.le_offset();
  kp.le_velocity = box.le_velocity();
  kp.dt = scene.dt();
  kp.lub = lub_ ? 1.0 : 0.0;
  kp.eta = lub_ ? lub_->eta : 0.0;
  kp.h_out = lub_ ? lub_->h_out : 0.0;
  kp.h_c = lub_ ? lub_->h_c : 1.0;
  kp.contact = contact_ ? 1.0 : 0.0;
  if (contact_) {
    kp.k_n = contact_->k_n;
    kp.k_t = contact_->k_t;
    kp.mu_p = contact_->mu_p;
    kp.friction = (contact_->mu_p > 0 && contact_->k_t > 0) ? 1.0 : 0.0;
  }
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
  job.kernel = kernel;
  job.active = &active_;
  job.kp = kp;
  // Vec3 is three packed doubles: the kernel reads the particle arrays as flat arrays.
  job.x = reinterpret_cast<const double*>(p.x.data());
  job.v = reinterpret_cast<const double*>(p.v.data());
  job.w = reinterpret_cast<const double*>(p.w.data());
  job.rad = p.radius.data();
  job.state = reinterpret_cast<double*>(list.pair_state().data());
  job.impulse = list.pair_impulse().data();
  job.impulse_before = list.pair_impulse_before().data();
  job.f = p.f.data();
  job.t = p.t.data();
  job.dst = split_.dst.data();
  job.springs = contact_.has_value();
  Vec3* const f = p.f.data();
  Vec3* const t = p.t.data();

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
      // Split: this range's squeeze pairs, in pair order (a local vector: see PairForces).
      std::vector<SqueezePair> squeeze;
      if (Split) {
        squeeze.swap(buf.sq[rr]);
        squeeze.clear();
      }
      pairs_of_range_as<Split>(mine, R > 1, !Split || log, squeeze, sums[rr].data());
      if (Split) buf.sq[rr].swap(squeeze);
    }
    if (R > 1) {
      // Each range adds what the other ranges left for its particles, in range order.
#pragma omp barrier
      // and copies its squeeze pairs into place (the order of the pairs)
      if (Split) buf.join_squeeze_pairs(tid, team);
      for (std::size_t o = tid; o < R; o += team) {
        split_.add_outside(o, f, buf.f);
        split_.add_outside(o, t, buf.t);
      }
    }
  }
  // One range: its squeeze pairs are the list (no copy, 64 bytes a pair; both keep capacity).
  if (Split && R == 1) buf.squeeze_pairs.swap(buf.sq[0]);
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
