#include "integrate/lubrication_splitting.hpp"

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "forces/drag_engine.hpp"
#include "integrate/velocity_verlet.hpp"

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
  const std::int32_t* body = nullptr;
  const double* inv_mass = nullptr;

  Vec3 velocity(Index i) const {
    const auto b = body[i];
    if (b < 0) return u[i];
    return V[b] + W[b].cross(arm[i]);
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

LubricationSplitting::LubricationSplitting(std::shared_ptr<PairForces> pairs, Scheme scheme,
                                           double tolerance, int max_sweeps)
    : pairs_(std::move(pairs)),
      scheme_(scheme),
      tolerance_(tolerance),
      max_sweeps_(max_sweeps),
      mob_(std::make_unique<Mobility>()) {
  if (!pairs_) throw InputError("LubricationSplitting: pairs must be a PairForces engine");
  if (!pairs_->lubrication())
    throw InputError("LubricationSplitting: the PairForces engine has no lubrication to split");
  require(std::isfinite(tolerance) && tolerance > 0 && tolerance < 1,
          "LubricationSplitting tolerance", tolerance, "in (0, 1)");
  require(max_sweeps >= 2 && max_sweeps <= 10000, "LubricationSplitting max_sweeps", max_sweeps,
          "in [2, 10000]");
  pairs_->set_squeeze_split(
      true, scheme == Scheme::Implicit
                ? TimeStepConstants::c_contact_implicit / TimeStepConstants::c_contact
                : 1.0);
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
  Index me = -1, pair_pos = -1, vv = -1;
  const auto& e = scene.engines;
  for (std::size_t k = 0; k < e.size(); ++k) {
    const auto pos = static_cast<Index>(k);
    if (e[k].get() == this) me = pos;
    if (e[k] == pairs_) pair_pos = pos;
    if (dynamic_cast<const VelocityVerlet*>(e[k].get()) && vv < 0) vv = pos;
    if (me >= 0 && pos > me && dynamic_cast<const StokesDrag*>(e[k].get()))
      throw InputError(
          "LubricationSplitting must come after every force engine: StokesDrag is after it "
          "in scene.engines");
  }
  if (pair_pos < 0 || pair_pos > me)
    throw InputError(
        "LubricationSplitting must come after the PairForces engine it was made with, in "
        "scene.engines");
  if (vv >= 0 && vv < me)
    throw InputError("LubricationSplitting must come before VelocityVerlet in scene.engines");
  checked_ = true;
}

namespace {
// One pass over the pairs, forward or backward. `update` returns the new impulse of pair k
// from its current normal velocity vn (shift included), its impulse so far and k's data.
// Returns the largest |change of an impulse|.
template <class Mob, class Update>
double sweep(const std::vector<SqueezePair>& pairs, const std::vector<double>& kinv,
             std::vector<double>& impulse, Mob& mob, bool forward, Update update) {
  double largest = 0;
  const auto n = static_cast<std::ptrdiff_t>(pairs.size());
  for (std::ptrdiff_t s = 0; s < n; ++s) {
    const auto k = static_cast<std::size_t>(forward ? s : n - 1 - s);
    const SqueezePair& q = pairs[k];
    const double vn = (mob.velocity(q.j) - mob.velocity(q.i)).dot(q.n) + q.shift;
    const double j_new = update(vn, impulse[k], kinv[k], q.zeta);
    const double dj = j_new - impulse[k];
    impulse[k] = j_new;
    mob.push(q.i, dj * q.n);
    mob.push(q.j, -dj * q.n);
    largest = std::max(largest, std::abs(dj));
  }
  return largest;
}

// Free spheres only: the same pass without the body indirection (the common case).
struct SphereMobility {
  Vec3* u;
  const double* inv_mass;
  Vec3 velocity(Index i) const { return u[i]; }
  void push(Index i, const Vec3& P) const { u[i] += P * inv_mass[i]; }
};
}  // namespace

void LubricationSplitting::apply(Scene& scene) {
  if (!checked_) check_order(scene);
  pairs_->take_squeeze_pairs();
  const auto& pairs = pairs_->squeeze_pairs();
  const std::size_t np = pairs.size();
  impulse_.assign(np, 0.0);
  if (np == 0) return;
  Particles& p = scene.particles;
  const RigidBodies& B = scene.bodies;
  const double dt = scene.dt();
  const Index n = p.size();
  Mobility& m = *mob_;
  // The first sweep's direction alternates with the step number (not an internal counter),
  // so a run resumed from a checkpoint repeats the uninterrupted one bit for bit.
  const Index parity = scene.step() % 2;
  m.body = p.body.data();
  m.inv_mass = p.inv_mass.data();
  m.u.resize(static_cast<std::size_t>(n));
  for (Index i = 0; i < n; ++i) m.u[i] = p.v[i] + p.f[i] * (dt * p.inv_mass[i]);
  const bool bodies = B.size() > 0;
  if (bodies) {
    const auto nb = static_cast<std::size_t>(B.size());
    m.V.resize(nb);
    m.L.resize(nb);
    m.W.resize(nb);
    m.inv_inertia.resize(nb);
    m.inv_body_mass.resize(nb);
    m.arm.assign(static_cast<std::size_t>(n), Vec3::Zero());
    for (Index b = 0; b < B.size(); ++b) {
      Vec3 F, T;
      B.loads(p, b, F, T);
      const Eigen::Matrix3d Q = B.rotation(b);
      m.inv_inertia[b] = Q * B.inertia[b].cwiseInverse().asDiagonal() * Q.transpose();
      m.inv_body_mass[b] = 1 / B.mass[b];
      m.V[b] = B.v[b] + F * (dt / B.mass[b]);
      m.L[b] = B.L[b] + T * dt;
      m.W[b] = m.inv_inertia[b] * m.L[b];
      for (Index k = 0; k < B.count[b]; ++k)
        m.arm[B.first[b] + k] = Q * B.offset[B.first_offset[b] + k];
    }
  }
  inv_mass_.resize(np);
  for (std::size_t k = 0; k < np; ++k)
    inv_mass_[k] =
        m.inverse_mass_along(pairs[k].i, pairs[k].n) + m.inverse_mass_along(pairs[k].j, pairs[k].n);

  // Warm start (implicit scheme): last step's impulse of each pair still in range, applied
  // to the velocities before the passes.
  auto& warm = pairs_->neighbours().pair_impulse();
  auto run_sweeps = [&](auto& mob) {
    if (scheme_ == Scheme::Implicit) {
      for (std::size_t k = 0; k < np; ++k) {
        const double j0 = warm[static_cast<std::size_t>(pairs[k].slot)];
        if (j0 == 0) continue;
        impulse_[k] = j0;
        mob.push(pairs[k].i, j0 * pairs[k].n);
        mob.push(pairs[k].j, -j0 * pairs[k].n);
      }
      auto be = [dt](double vn, double j_old, double kinv, double zeta) {
        const double zdt = zeta * dt;
        return zdt * (vn + kinv * j_old) / (1 + zdt * kinv);
      };
      int s = 0;
      for (; s < max_sweeps_; ++s) {
        const double change = sweep(pairs, inv_mass_, impulse_, mob, (s + parity) % 2 == 0, be);
        double largest = 0;
        for (const double j : impulse_) largest = std::max(largest, std::abs(j));
        if (s >= 1 && change <= tolerance_ * largest) break;
      }
      last_sweeps_ = std::min(s + 1, max_sweeps_);
      for (std::size_t k = 0; k < np; ++k)
        warm[static_cast<std::size_t>(pairs[k].slot)] = impulse_[k];
    } else {
      // Exact relaxation over dt/2 per sweep, forward then backward (Strang-symmetric).
      auto exact = [dt](double vn, double j_old, double kinv, double zeta) {
        const double decay = std::exp(-zeta * kinv * 0.5 * dt);
        return j_old + vn * (1 - decay) / kinv;
      };
      sweep(pairs, inv_mass_, impulse_, mob, parity == 0, exact);
      sweep(pairs, inv_mass_, impulse_, mob, parity != 0, exact);
      last_sweeps_ = 2;
    }
  };
  if (bodies) {
    run_sweeps(m);
  } else {
    SphereMobility sm{m.u.data(), p.inv_mass.data()};
    run_sweeps(sm);
  }
  total_sweeps_ += last_sweeps_;
  ++steps_;

  // The impulses as forces over the step, and their stress (SPEC §5).
  const bool stress = scene.particle_stress_requested();
  const double inv_dt = 1 / dt;
  double w[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (std::size_t k = 0; k < np; ++k) {
    const SqueezePair& q = pairs[k];
    const Vec3 f_i = (impulse_[k] * inv_dt) * q.n;
    p.f[q.i] += f_i;
    p.f[q.j] -= f_i;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) w[3 * a + b] += q.d[a] * f_i[b];
    if (stress) {
      const Mat3 half = 0.5 * q.d * f_i.transpose();
      p.stress_lubrication[q.i] += half;
      p.stress_lubrication[q.j] += half;
    }
  }
  scene.sums.virial_lubrication -= Eigen::Map<const Mat3>(w);
}

double LubricationSplitting::residual(const Scene& scene) const {
  const auto& pairs = pairs_->squeeze_pairs();
  if (pairs.empty() || impulse_.size() != pairs.size()) return 0.0;
  const double dt = scene.dt();
  double worst = 0, scale = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const SqueezePair& q = pairs[k];
    const double vn = (mob_->velocity(q.j) - mob_->velocity(q.i)).dot(q.n) + q.shift;
    worst = std::max(worst, std::abs(impulse_[k] - q.zeta * dt * vn));
    scale = std::max(scale, std::abs(impulse_[k]));
  }
  return scale > 0 ? worst / scale : 0.0;
}

}  // namespace densus
