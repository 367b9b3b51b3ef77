#include "integrate/lubrication_splitting.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

// Velocities at the end of the step as the other forces leave them, and how an impulse P
// applied at a particle changes them: a free sphere gets P/m; a rod member moves its body,
// dV = P/M and dL = r x P (r = member - centre of mass), so dW = I^-1 (r x P).
struct LubricationSplitting::Mobility {
  std::vector<Vec3> u;                       // free spheres
  std::vector<Vec3> V, L, W;                 // bodies
  std::vector<Eigen::Matrix3d> inv_inertia;  // lab frame, at the current orientation
  std::vector<double> inv_body_mass;
  std::vector<Vec3> arm;  // members: r_m - R, lab frame
  // Members wrapped across the sheared (y) boundary apart from their body's centre carry
  // velocities in their image's frame, shifted by -k u_LE in x (Box::wrap, k the extra y
  // wraps); the pairs' shifts assume those velocities, so the members' are shifted alike.
  std::vector<double> le_shift;
  const std::int32_t* body = nullptr;
  const double* inv_mass = nullptr;

  Vec3 velocity(Index i) const {
    const auto b = body[i];
    if (b < 0) return u[i];
    Vec3 v = V[b] + W[b].cross(arm[i]);
    v.x() += le_shift[i];
    return v;
  }
  void push(Index i, const Vec3& P) {
    const auto b = body[i];
    if (b < 0) {
      u[i] += P * inv_mass[i];
      return;
    }
    V[b] += P * inv_body_mass[b];
    const Vec3 dl = arm[i].cross(P);
    L[b] += dl;
    W[b] += inv_inertia[b] * dl;
  }
  // n . (velocity change per unit impulse along n).
  double inverse_mass_along(Index i, const Vec3& n) const {
    const auto b = body[i];
    if (b < 0) return inv_mass[i];
    const Vec3 rn = arm[i].cross(n);
    return inv_body_mass[b] + rn.dot(inv_inertia[b] * rn);
  }
};

LubricationSplitting::LubricationSplitting(std::shared_ptr<Engine> engine, SqueezeSource* pairs,
                                           Scheme scheme, double tolerance, int max_sweeps)
    : engine_(std::move(engine)),
      pairs_(pairs),
      scheme_(scheme),
      tolerance_(tolerance),
      max_sweeps_(max_sweeps),
      mob_(std::make_unique<Mobility>()) {
  if (!pairs_) throw InputError("LubricationSplitting: pairs must be a PairForces engine");
  if (!pairs_->squeeze_lubrication())
    throw InputError("LubricationSplitting: the PairForces engine has no lubrication to split");
  lub_ = *pairs_->squeeze_lubrication();
  require(std::isfinite(tolerance) && tolerance > 0 && tolerance < 1,
          "LubricationSplitting tolerance", tolerance, "in (0, 1)");
  require(max_sweeps >= 2 && max_sweeps <= 10000, "LubricationSplitting max_sweeps", max_sweeps,
          "in [2, 10000]");
}

LubricationSplitting::~LubricationSplitting() = default;

std::string LubricationSplitting::scheme_name(Scheme s) {
  return s == Scheme::Implicit ? "implicit" : "shardlow";
}

LubricationSplitting::Scheme LubricationSplitting::scheme_from_name(const std::string& name) {
  if (name == "implicit") return Scheme::Implicit;
  if (name == "shardlow") return Scheme::Shardlow;
  throw InputError("lubrication splitting scheme = '" + name +
                   "' is invalid: must be implicit or shardlow");
}

void LubricationSplitting::check_order(const Scene& scene) {
  // Its squeeze pairs come from the pair engine it was made with, which must be one of the
  // scene's force engines (the scene runs them all before this sub-step).
  if (std::find(scene.forces.begin(), scene.forces.end(), engine_) == scene.forces.end())
    throw InputError(
        "LubricationSplitting: the PairForces engine it was made with is not one of "
        "scene.forces");
  if (!scene.pair_state().squeeze_split().on)
    throw InputError(
        "LubricationSplitting runs, but the scene's pair engine does not split the squeeze: "
        "give it to the scene's integrator (SplitIntegrator), not as an engine of its own");
  checked_ = true;
}

namespace {
// Fewest Gauss-Seidel passes per step. The test after a pass is the same whichever pass it
// is (no impulse changed by more than tolerance x the largest), so a start good enough to
// pass it at once needs no second pass. Measured at phi 0.56, N 1000 (count_instructions):
// passes per step 3.72 from last step's impulses with at least 2 passes, 2.63 from their
// linear extrapolation, 2.37 with the extrapolation and at least 1.
constexpr int kMinSweeps = 1;

// Largest |change of an impulse| in a pass and largest |impulse| after it.
struct PassResult {
  double change = 0, largest = 0;
};

// One pass over the pairs [begin, end), forward or backward: pair k's impulse changes by
//   dJ_k = cv_k vn_k - cj_k J_k,
// vn_k its current normal velocity (own impulse and shift included). Backward Euler:
// cv = zeta dt / (1 + zeta dt kinv), cj = 1 / (1 + zeta dt kinv); exact relaxation over
// dt/2 (Shardlow): cv = (1 - exp(-zeta kinv dt/2)) / kinv, cj = 0.
template <class Pair, class Mob>
PassResult sweep(Pair* pairs, Mob& mob, std::size_t begin, std::size_t end, bool forward) {
  PassResult r;
  const std::size_t count = end - begin;
  for (std::size_t s = 0; s < count; ++s) {
    Pair& q = pairs[forward ? begin + s : end - 1 - s];
    const Vec3 n(q.nx, q.ny, q.nz);
    const double vn = (mob.velocity(q.j) - mob.velocity(q.i)).dot(n) + q.shift;
    const double dj = q.cv * vn - q.cj * q.impulse;
    q.impulse += dj;
    const Vec3 P = dj * n;
    mob.push(q.i, P);
    mob.push(q.j, -P);
    r.change = std::max(r.change, std::abs(dj));
    r.largest = std::max(r.largest, std::abs(q.impulse));
  }
  return r;
}

// Free spheres only (the common case): the same pass without the body indirection, in
// scalar arithmetic on the velocity array (Eigen's SSE code for 3-vectors spends half its
// instructions on shuffles here; measured with bench/engine/count_instructions).
struct SphereMobility {
  Vec3* u;
  const double* inv_mass;
  void push(Index i, const Vec3& P) const { u[i] += P * inv_mass[i]; }
};

template <class Pair>
PassResult sweep(Pair* pairs, SphereMobility& mob, std::size_t begin, std::size_t end,
                 bool forward) {
  PassResult r;
  double* u = mob.u->data();
  const double* im = mob.inv_mass;
  const std::size_t count = end - begin;
  const std::ptrdiff_t step = forward ? 1 : -1;
  std::size_t k = forward ? begin : end - 1;
  for (std::size_t s = 0; s < count; ++s, k += static_cast<std::size_t>(step)) {
    Pair& q = pairs[k];
    double* ui = u + 3 * q.i;
    double* uj = u + 3 * q.j;
    const double nx = q.nx, ny = q.ny, nz = q.nz;
    const double vn = (uj[0] - ui[0]) * nx + (uj[1] - ui[1]) * ny + (uj[2] - ui[2]) * nz + q.shift;
    const double dj = q.cv * vn - q.cj * q.impulse;
    const double j_new = q.impulse + dj;
    q.impulse = j_new;
    const double pi_ = dj * im[q.i], pj = dj * im[q.j];
    ui[0] += pi_ * nx;
    ui[1] += pi_ * ny;
    ui[2] += pi_ * nz;
    uj[0] -= pj * nx;
    uj[1] -= pj * ny;
    uj[2] -= pj * nz;
    r.change = std::max(r.change, std::abs(dj));
    r.largest = std::max(r.largest, std::abs(j_new));
  }
  return r;
}
}  // namespace

void LubricationSplitting::apply(Scene& scene) {
  if (!checked_) check_order(scene);
  pairs_->take_squeeze_pairs();
  Particles& p = scene.particles;
  const RigidBodies& B = scene.bodies;
  const bool bodies = B.size() > 0;
  const LubricationParams& lub = lub_;
  // Longest pair: a_i + a_j + h_out a' for the two largest radii.
  double a_max = 0;
  for (const double a : p.radius) a_max = std::max(a_max, a);
  const std::vector<SqueezePair>& listed = pairs_->squeeze_pairs();
  blocks_.order(listed, p, scene.box, (2 + lub.h_out) * a_max);
  const std::int32_t* source = blocks_.source().data();
  const std::size_t np = listed.size();
  work_.resize(np);
  if (np == 0) return;
  const double dt = scene.dt();
  const Index n = p.size();
  Mobility& m = *mob_;
  // The first sweep's direction alternates with the step number (not an internal counter),
  // so a run resumed from a checkpoint repeats the uninterrupted one bit for bit.
  const Index parity = scene.step() % 2;
  // Threads as in the pair loop; a push to a rod member moves its whole body, which may
  // reach into other blocks, so scenes with rods sweep on one thread (same order).
  const int nthreads = (n >= kMinParallel && !bodies) ? omp_get_max_threads() : 1;
  m.body = p.body.data();
  m.inv_mass = p.inv_mass.data();
  m.u.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static) num_threads(nthreads)
  for (Index i = 0; i < n; ++i) m.u[i] = p.v[i] + p.f[i] * (dt * p.inv_mass[i]);
  if (bodies) {
    const auto nb = static_cast<std::size_t>(B.size());
    m.V.resize(nb);
    m.L.resize(nb);
    m.W.resize(nb);
    m.inv_inertia.resize(nb);
    m.inv_body_mass.resize(nb);
    m.arm.assign(static_cast<std::size_t>(n), Vec3::Zero());
    m.le_shift.assign(static_cast<std::size_t>(n), 0.0);
    for (Index b = 0; b < B.size(); ++b) {
      Vec3 F, T;
      B.loads(p, b, F, T);
      const Eigen::Matrix3d Q = B.rotation(b);
      m.inv_inertia[b] = Q * B.inertia[b].cwiseInverse().asDiagonal() * Q.transpose();
      m.inv_body_mass[b] = 1 / B.mass[b];
      m.V[b] = B.v[b] + F * (dt / B.mass[b]);
      m.L[b] = B.L[b] + T * dt;
      m.W[b] = m.inv_inertia[b] * m.L[b];
      for (Index k = 0; k < B.count[b]; ++k) {
        const Index i = B.first[b] + k;
        m.arm[i] = Q * B.offset[B.first_offset[b] + k];
        m.le_shift[i] = -(p.image[i].y() - B.image[b].y()) * scene.box.le_velocity();
      }
    }
  }
  const bool implicit = scheme_ == Scheme::Implicit;
  auto& warm = scene.pair_state().list().pair_impulse();
  auto& warm_before = scene.pair_state().list().pair_impulse_before();

  // Runs fn(begin, end, forward) on the pairs of every block, colour by colour (in reverse
  // for a backward pass); the blocks of one colour are shared among the threads.
  const PairBlocks& blk = blocks_;
  auto by_blocks = [&blk](bool forward, auto&& fn) {
    const int nc = blk.colours();
    for (int sc = 0; sc < nc; ++sc) {
      const int c = forward ? sc : nc - 1 - sc;
      const int b0 = blk.first_block(c), b1 = blk.first_block(c + 1);
#pragma omp for schedule(static)
      for (int sb = b0; sb < b1; ++sb) {
        const int b = forward ? sb : b0 + b1 - 1 - sb;
        fn(blk.pair_begin(b), blk.pair_begin(b + 1), forward);
      }
    }
  };
  // The same without the barrier after the last colour, for the passes (whose convergence
  // test synchronises). A separate lambda: GCC inlines fn into by_blocks only with one loop.
  auto by_blocks_then_test = [&blk](bool forward, auto&& fn) {
    const int nc = blk.colours();
    for (int sc = 0; sc < nc; ++sc) {
      const int c = forward ? sc : nc - 1 - sc;
      const int b0 = blk.first_block(c), b1 = blk.first_block(c + 1);
      if (sc + 1 < nc) {
#pragma omp for schedule(static)
        for (int sb = b0; sb < b1; ++sb) {
          const int b = forward ? sb : b0 + b1 - 1 - sb;
          fn(blk.pair_begin(b), blk.pair_begin(b + 1), forward);
        }
      } else {
#pragma omp for schedule(static) nowait
        for (int sb = b0; sb < b1; ++sb) {
          const int b = forward ? sb : b0 + b1 - 1 - sb;
          fn(blk.pair_begin(b), blk.pair_begin(b + 1), forward);
        }
      }
    }
  };
  auto run_sweeps = [&](auto& mob) {
    SweepPair* w = work_.data();
    // Per thread, for even and odd passes: a thread may write the next pass's entry while
    // another still reads this pass's, so one barrier per pass suffices.
    std::vector<PassResult> part(2 * static_cast<std::size_t>(nthreads));
    int passes = 0;
#pragma omp parallel num_threads(nthreads)
    {
      const auto tid = static_cast<std::size_t>(omp_get_thread_num());
      // Each pair's working record, in the order of the passes: update coefficients (see
      // sweep()) from its inverse effective mass along n and, for the implicit scheme, the
      // start of the passes, pushed into the velocities: the linear extrapolation of the last
      // two steps' impulses where the pair was lubricated in both (impulses change smoothly
      // as pairs approach or part), else the last one.
      by_blocks(true, [&](std::size_t b, std::size_t e, bool) {
        for (std::size_t d = b; d < e; ++d) {
          const SqueezePair& q = listed[static_cast<std::size_t>(source[d])];
          SweepPair& r = w[d];
          r.i = q.i;
          r.j = q.j;
          r.nx = q.n.x();
          r.ny = q.n.y();
          r.nz = q.n.z();
          r.shift = q.shift;
          const double kinv = bodies
                                  ? m.inverse_mass_along(q.i, q.n) + m.inverse_mass_along(q.j, q.n)
                                  : p.inv_mass[q.i] + p.inv_mass[q.j];
          const double zdt = q.zeta * dt;
          if (implicit) {
            const double c = 1 / (1 + zdt * kinv);
            r.cv = zdt * c;
            r.cj = c;
            const auto slot = static_cast<std::size_t>(q.slot);
            const double last = warm[slot], before = warm_before[slot];
            r.impulse = (last != 0 && before != 0) ? 2 * last - before : last;
            if (r.impulse != 0) {
              const Vec3 P = r.impulse * q.n;
              mob.push(q.i, P);
              mob.push(q.j, -P);
            }
          } else {
            r.cv = -std::expm1(-0.5 * zdt * kinv) / kinv;
            r.cj = 0;
            r.impulse = 0;
          }
        }
      });
      const int most = implicit ? max_sweeps_ : 2;
      for (int s = 0; s < most; ++s) {
        PassResult mine;
        const bool forward = (s + parity) % 2 == 0;
        by_blocks_then_test(forward, [&](std::size_t b, std::size_t e, bool fwd) {
          const PassResult r = sweep(w, mob, b, e, fwd);
          mine.change = std::max(mine.change, r.change);
          mine.largest = std::max(mine.largest, r.largest);
        });
        const std::size_t half =
            static_cast<std::size_t>(s % 2) * static_cast<std::size_t>(nthreads);
        part[half + tid] = mine;
#pragma omp barrier
        PassResult all;  // every thread takes the same decision from the same numbers
        for (std::size_t t = 0; t < static_cast<std::size_t>(nthreads); ++t) {
          all.change = std::max(all.change, part[half + t].change);
          all.largest = std::max(all.largest, part[half + t].largest);
        }
        const bool done = implicit && s >= kMinSweeps - 1 && all.change <= tolerance_ * all.largest;
        if (done || s == most - 1) {
#pragma omp single
          passes = s + 1;
          break;
        }
      }
    }
    last_sweeps_ = passes;
  };
  if (bodies) {
    run_sweeps(m);
  } else {
    SphereMobility sm{m.u.data(), p.inv_mass.data()};
    run_sweeps(sm);
  }
  total_sweeps_ += last_sweeps_;
  ++steps_;

  // The impulses as forces over the step, and their stress (SPEC §5); the warm start of the
  // next step. (Summed per pair, not set per particle from m (u - v) / dt, which would lose
  // Newton's third law to rounding: u - v cancels at small dt.)
  const bool stress = scene.particle_stress_requested();
  const double inv_dt = 1 / dt;
  Mat3 virial = Mat3::Zero();
#pragma omp parallel num_threads(nthreads)
  {
    Mat3 w = Mat3::Zero();
    by_blocks(true, [&](std::size_t b, std::size_t e, bool) {
      // Block sums in locals (the compiler keeps them in registers, not the captured ones).
      double wxx = 0, wyy = 0, wzz = 0, wxy = 0, wxz = 0, wyz = 0;
      for (std::size_t d = b; d < e; ++d) {
        const SweepPair& r = work_[d];
        const SqueezePair& q = listed[static_cast<std::size_t>(source[d])];
        if (implicit) {
          const auto slot = static_cast<std::size_t>(q.slot);
          warm_before[slot] = warm[slot];
          warm[slot] = r.impulse;
        }
        const double fn = r.impulse * inv_dt;
        const Vec3 f_i = fn * q.n;
        p.f[q.i] += f_i;
        p.f[q.j] -= f_i;
        // d (x) f_i = r fn n (x) n: symmetric
        const double sr = q.r * fn;
        const double nx = r.nx, ny = r.ny, nz = r.nz;
        wxx += sr * nx * nx;
        wyy += sr * ny * ny;
        wzz += sr * nz * nz;
        wxy += sr * nx * ny;
        wxz += sr * nx * nz;
        wyz += sr * ny * nz;
        if (stress) {
          const Mat3 half = (0.5 * sr) * q.n * q.n.transpose();
          p.stress_lubrication[q.i] += half;
          p.stress_lubrication[q.j] += half;
        }
      }
      Mat3 wb;
      wb << wxx, wxy, wxz, wxy, wyy, wyz, wxz, wyz, wzz;
      w += wb;
    });
    // Thread order fixed, so the sum is the same at every run with the same thread count.
#pragma omp for ordered schedule(static, 1)
    for (int t = 0; t < omp_get_num_threads(); ++t) {
#pragma omp ordered
      virial += w;
    }
  }
  scene.sums.virial_lubrication -= virial;
}

std::vector<SqueezePair> LubricationSplitting::ordered_pairs() const {
  const auto& listed = pairs_->squeeze_pairs();
  std::vector<SqueezePair> out;
  for (const std::int32_t k : blocks_.source()) out.push_back(listed[static_cast<std::size_t>(k)]);
  return out;
}

std::vector<double> LubricationSplitting::impulses() const {
  std::vector<double> out;
  for (const SweepPair& r : work_) out.push_back(r.impulse);
  return out;
}

double LubricationSplitting::residual(const Scene& scene) const {
  const auto& listed = pairs_->squeeze_pairs();
  if (work_.empty() || blocks_.source().size() != work_.size()) return 0.0;
  const double dt = scene.dt();
  double worst = 0, scale = 0;
  for (std::size_t d = 0; d < work_.size(); ++d) {
    const SweepPair& r = work_[d];
    const SqueezePair& q = listed[static_cast<std::size_t>(blocks_.source()[d])];
    const double vn = (mob_->velocity(q.j) - mob_->velocity(q.i)).dot(q.n) + q.shift;
    worst = std::max(worst, std::abs(r.impulse - q.zeta * dt * vn));
    scale = std::max(scale, std::abs(r.impulse));
  }
  return scale > 0 ? worst / scale : 0.0;
}

}  // namespace densus
