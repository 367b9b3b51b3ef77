#include "forces/pair_batch.hpp"

#include <omp.h>

#include <algorithm>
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
  const double* reach2 = a.reach2.data() + q0;
  const double* zeta_h = a.zeta_h.data() + q0;
  const double* log_shape = a.log_shape.data() + q0;
  const double* h_floor = a.h_floor.data() + q0;
  const double* a_min = a.a_min.data() + q0;
  // The parameters as values: a select between a struct member and 0 would be a masked load,
  // which the vectoriser does not do.
  const double lx = kp.lx, ly = kp.ly, lz = kp.lz, hx = kp.hx, hy = kp.hy, hz = kp.hz;
  const double offset = kp.offset, le_velocity = kp.le_velocity, dt = kp.dt, lub = kp.lub;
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
    const double r2 = dx * dx + dy * dy + dz * dz;
    const bool in = r2 < reach2[p];
    const double r = std::sqrt(r2);
    const double inv_r = 1.0 / r;
    const double nx = dx * inv_r, ny = dy * inv_r, nz = dz * inv_r;
    const double ai = rad[I[p]], aj = rad[J[p]];
    const double h = r - ai - aj;

    // Relative velocity of j's surface w.r.t. i's at the contact point (pair_geometry.hpp).
    const double ox = ai * w[i3] + aj * w[j3], oy = ai * w[i3 + 1] + aj * w[j3 + 1],
                 oz = ai * w[i3 + 2] + aj * w[j3 + 2];
    const double ux = v[j3] - v[i3] - ky * le_velocity - (oy * nz - oz * ny);
    const double uy = v[j3 + 1] - v[i3 + 1] - (oz * nx - ox * nz);
    const double uz = v[j3 + 2] - v[i3 + 2] - (ox * ny - oy * nx);
    const double vn = ux * nx + uy * ny + uz * nz;
    const double vtx = ux - vn * nx, vty = uy - vn * ny, vtz = uz - vn * nz;

    // Lubrication (SPEC §3.2): squeeze along n, and the log term along v_t.
    const double floor = h_floor[p];  // a value, not std::max's reference: a plain load
    const double h_eff = h > floor ? h : floor;
    const double zeta = lub * zeta_h[p] / h_eff;
    // Split: the squeeze is left to the splitting integrator (its SqueezePair below).
    const double squeeze = (in && !Split) ? zeta * vn : 0.0;
    double tlx = 0, tly = 0, tlz = 0;
    if constexpr (Log) {
      const double c_all = lub * log_shape[p] * std::log(a_min[p] / h_eff);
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
    out.flx[p] = flx;
    out.fly[p] = fly;
    out.flz[p] = flz;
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
  for (auto* v : {&reach2, &zeta_h, &log_shape, &h_floor, &a_min}) v->clear();
  i.clear();
  j.clear();
  k.clear();
  const Index n = p.size();
  for (Index a = 0; a < n; ++a) {
    const double ai = p.radius[a];
    for (std::int64_t q = offsets[a]; q < offsets[a + 1]; ++q) {
      const Index b = partners[q];
      const double aj = p.radius[b];
      Vec3 d = p.x[b] - p.x[a];
      box.minimum_image(d);
      const double amin = std::min(ai, aj);
      const double reach = ai + aj + gap_rel * amin;
      if (d.squaredNorm() >= (reach + margin_) * (reach + margin_)) continue;
      i.push_back(static_cast<std::int32_t>(a));
      j.push_back(static_cast<std::int32_t>(b));
      k.push_back(q);
      reach2.push_back(reach * reach);
      // The coefficients of forces/lubrication.hpp with h_eff (resp. ln(a'/h_eff)) factored
      // out; 0 without lubrication (the kernel multiplies by its on/off flag as well).
      zeta_h.push_back(lub ? squeeze_coefficient(lub->eta, ai, aj, 1.0) : 0.0);
      log_shape.push_back(lub ? shear_log_shape(lub->eta, ai, aj) : 0.0);
      // Without lubrication any positive floor: it keeps the unused h_eff away from 0 (0/0).
      h_floor.push_back(lub ? lub->h_c * amin : 1.0);
      a_min.push_back(amin);
    }
  }
  // Padding for the last chunk: pairs of particle 0 with itself, out of range.
  count_ = i.size();
  for (int q = 0; q < kChunk; ++q) {
    i.push_back(0);
    j.push_back(0);
    k.push_back(0);
    reach2.push_back(0.0);
    zeta_h.push_back(0.0);
    log_shape.push_back(0.0);
    h_floor.push_back(1.0);
    a_min.push_back(1.0);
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
  buf.squeeze_pairs.clear();  // filled below in split mode
  split ? run<true>(scene, list, log, buf) : run<false>(scene, list, log, buf);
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
  kp.contact = contact_ ? 1.0 : 0.0;
  if (contact_) {
    kp.k_n = contact_->k_n;
    kp.k_t = contact_->k_t;
    kp.mu_p = contact_->mu_p;
    kp.friction = (contact_->mu_p > 0 && contact_->k_t > 0) ? 1.0 : 0.0;
  }
  const Index n = p.size();
  const auto un = static_cast<std::size_t>(n);
  const std::size_t pairs = active_.size();
  const int nthreads = n >= kMinParallel ? omp_get_max_threads() : 1;
  buf.f.resize(static_cast<std::size_t>(nthreads));
  buf.t.resize(static_cast<std::size_t>(nthreads));
  buf.sq.resize(static_cast<std::size_t>(nthreads));
  if (pairs == 0) return;
  // Vec3 is three packed doubles: the kernel reads the particle arrays as flat arrays.
  const auto* x = reinterpret_cast<const double*>(p.x.data());
  const auto* v = reinterpret_cast<const double*>(p.v.data());
  const auto* w = reinterpret_cast<const double*>(p.w.data());
  const double* rad = p.radius.data();
  auto* state = reinterpret_cast<double*>(list.pair_state().data());
  auto& impulse = list.pair_impulse();
  auto& impulse_before = list.pair_impulse_before();
  const auto& I = active_.i;
  const auto& J = active_.j;
  const auto& K = active_.k;
  Mat3 wc_total = Mat3::Zero(), wl_total = Mat3::Zero();
  double contacts_total = 0;
  const bool springs = contact_.has_value();
  // The first active pair of particle i or above (pairs are sorted by i).
  auto row_start = [&](std::size_t i) {
    return static_cast<std::size_t>(std::lower_bound(I.begin(),
                                                     I.begin() + static_cast<std::ptrdiff_t>(pairs),
                                                     static_cast<std::int32_t>(i)) -
                                    I.begin());
  };

  int team_size = 1;  // the threads the runtime gave (buf.sq beyond them is stale)
#pragma omp parallel num_threads(nthreads)
  {
    const int tid = omp_get_thread_num();
    const int team = omp_get_num_threads();
    if (tid == 0) team_size = team;
    Vec3* f = p.f.data();
    Vec3* t = p.t.data();
    if (tid > 0) {
      auto& fb = buf.f[static_cast<std::size_t>(tid)];
      auto& tb = buf.t[static_cast<std::size_t>(tid)];
      fb.assign(un, Vec3::Zero());
      tb.assign(un, Vec3::Zero());
      f = fb.data();
      t = tb.data();
    }
    // Each thread takes the pairs of a contiguous range of particles i, as the generic loop
    // does, and every sum below runs in pair order with the out-of-range pairs adding exact
    // zeros: so the result does not depend on which pairs the active list holds (a run
    // resumed from a checkpoint, whose lists are built afresh, continues bit for bit).
    const std::size_t lo = row_start(static_cast<std::size_t>(n) * static_cast<std::size_t>(tid) /
                                     static_cast<std::size_t>(team));
    const std::size_t hi =
        row_start(static_cast<std::size_t>(n) * static_cast<std::size_t>(tid + 1) /
                  static_cast<std::size_t>(team));
    double wc[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0}, wl[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
    double contacts = 0;
    ChunkOut out;
    // Split: this thread's squeeze pairs, in pair order (a local vector: see PairForces).
    std::vector<SqueezePair> squeeze;
    if (Split) {
      squeeze.swap(buf.sq[static_cast<std::size_t>(tid)]);
      squeeze.clear();
    }
    std::size_t cur = lo < hi ? static_cast<std::size_t>(I[lo]) : 0;
    Vec3 f_cur = Vec3::Zero(), arm_cur = Vec3::Zero();  // i's sums while i does not change
    for (std::size_t q0 = lo; q0 < hi; q0 += kChunk) {
      const int m = static_cast<int>(std::min<std::size_t>(kChunk, hi - q0));
      kernel(active_, q0, x, v, w, rad, state, kp, out);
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
        const double fl[3] = {out.flx[q], out.fly[q], out.flz[q]};
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            wc[3 * r + c] += d[r] * fc[c];
            wl[3 * r + c] += d[r] * fl[c];
          }
        const Vec3 fq(fl[0] + fc[0], fl[1] + fc[1], fl[2] + fc[2]);
        const Vec3 arm(out.ax[q], out.ay[q], out.az[q]);
        f_cur += fq;
        arm_cur += arm;
        f[b] -= fq;
        t[b] += rad[b] * arm;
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
            impulse[static_cast<std::size_t>(K[s])] = 0;
            impulse_before[static_cast<std::size_t>(K[s])] = 0;
          }
        }
      }
    }
    if (lo < hi) {
      f[cur] += f_cur;
      t[cur] += rad[cur] * arm_cur;
    }
#pragma omp critical
    {
      wc_total -= Eigen::Map<const Mat3>(wc);
      wl_total -= Eigen::Map<const Mat3>(wl);
      contacts_total += contacts;
    }
    if (Split) buf.sq[static_cast<std::size_t>(tid)].swap(squeeze);
    if (team > 1) {
#pragma omp barrier
#pragma omp for schedule(static)
      for (Index q = 0; q < n; ++q)
        for (int b = 1; b < team; ++b) {
          p.f[q] += buf.f[static_cast<std::size_t>(b)][static_cast<std::size_t>(q)];
          p.t[q] += buf.t[static_cast<std::size_t>(b)][static_cast<std::size_t>(q)];
        }
    }
  }
  if (Split) {  // the squeeze pairs of all threads in thread order: the order of the pairs
    if (team_size == 1) {
      buf.squeeze_pairs.swap(buf.sq[0]);  // no copy (64 bytes a pair); both keep their capacity
    } else {
      for (int b = 0; b < team_size; ++b) {
        const auto& part = buf.sq[static_cast<std::size_t>(b)];
        buf.squeeze_pairs.insert(buf.squeeze_pairs.end(), part.begin(), part.end());
      }
    }
  }
  scene.sums.virial_contact += wc_total;
  scene.sums.virial_lubrication += wl_total;
  scene.sums.contacts += static_cast<Index>(contacts_total);
}

}  // namespace densus
