#include "forces/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/errors.hpp"
#include "core/scene.hpp"

namespace densus {

namespace {
double max_gap_rel(const std::optional<LubricationParams>& lub) {
  return lub ? lub->h_out : 0.0;  // contact alone needs only touching pairs
}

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
}  // namespace

PairForces::PairForces(std::optional<LubricationParams> lubrication,
                       std::optional<ContactParams> contact, double skin)
    : lub_(lubrication),
      contact_(contact),
      list_(skin, max_gap_rel(lubrication)),
      batch_(lubrication, contact) {
  if (lub_) lub_->validate();
  if (contact_) contact_->validate();
}

void PairForces::update_neighbours(const Scene& scene) {
  if (list_.needs_rebuild(scene.particles, scene.box)) list_.build(scene.particles, scene.box);
}

void PairForces::add_time_step_limits(const Scene& scene, TimeStepLimits& lim) const {
  const auto& p = scene.particles;
  if (p.size() == 0) return;
  // Distinct radii present (bidisperse scenes have two): the limits depend on pair types.
  std::vector<double> radii(p.radius);
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  const double rho = scene.rho();
  auto mass = [&](double a) { return rho * 4.0 / 3.0 * pi * a * a * a; };
  if (contact_) {
    const double m_min = mass(radii.front());
    const double factor = (squeeze_split_ && lub_) ? contact_dt_factor_ : 1.0;
    lim.contact = std::min(
        lim.contact, factor * TimeStepConstants::c_contact * std::sqrt(m_min / contact_->k_n));
  }
  if (lub_) {
    for (double ai : radii)
      for (double aj : radii) {
        const double h_c = lub_->h_c * std::min(ai, aj);
        const double mi = mass(ai), mj = mass(aj);
        if (!squeeze_split_) {
          // Explicit squeeze: the relaxation of the normal relative velocity at h_c.
          const double m_eff = mi * mj / (mi + mj);
          const double zeta = squeeze_coefficient(lub_->eta, ai, aj, h_c);
          lim.lubrication =
              std::min(lim.lubrication, TimeStepConstants::c_lubrication * m_eff / zeta);
        }
        if (lub_->log_term) {
          // The log shear term stays explicit in every scheme: relaxation of the tangential
          // relative surface velocity, whose inverse effective mass counts the spins too
          // (1/m + a^2/I = 3.5/m for a solid sphere). About 2.5x above the implicit contact limit.
          const double inv_m_t =
              1 / mi + 1 / mj + ai * ai / (0.4 * mi * ai * ai) + aj * aj / (0.4 * mj * aj * aj);
          const double zeta_t = shear_log_coefficient(lub_->eta, ai, aj, std::min(ai, aj), h_c);
          lim.lubrication =
              std::min(lim.lubrication, TimeStepConstants::c_lubrication / (inv_m_t * zeta_t));
        }
      }
  }
}

void PairForces::apply(Scene& scene) {
  if (!lub_ && !contact_) return;
  if (squeeze_split_ && !squeeze_taken_)
    throw InputError(
        "PairForces leaves the squeeze term to LubricationSplitting, but no "
        "LubricationSplitting ran after it last step: add it to scene.engines after the force "
        "engines and before VelocityVerlet");
  squeeze_taken_ = !(squeeze_split_ && lub_);
  if (fast_path_ && batch_.handles(scene)) {
    // It keeps the list up to date; split: it lists the squeeze pairs instead of the force.
    batch_.apply(scene, list_, squeeze_split_ && lub_ ? &squeeze_pairs_ : nullptr);
    if (!(squeeze_split_ && lub_)) squeeze_pairs_.clear();
    return;
  }
  update_neighbours(scene);
  const bool stress = scene.particle_stress_requested();
  if (lub_ && contact_) {
    stress ? loop<true, true, true>(scene) : loop<true, true, false>(scene);
  } else if (lub_) {
    stress ? loop<true, false, true>(scene) : loop<true, false, false>(scene);
  } else {
    stress ? loop<false, true, true>(scene) : loop<false, true, false>(scene);
  }
}

template <bool Lub, bool Contact, bool Stress>
void PairForces::loop(Scene& scene) {
  Particles& p = scene.particles;
  const Box& box = scene.box;
  const double dt = scene.dt();
  const Index n = p.size();
  const auto& offsets = list_.offsets();
  const auto& partners = list_.partners();
  auto& state = list_.pair_state();
  auto& impulse = list_.pair_impulse();
  auto& impulse_before = list_.pair_impulse_before();
  // Threads pay off only for larger systems; small ones run on one thread.
  const int nthreads = n >= kMinParallel ? omp_get_max_threads() : 1;
  const auto un = static_cast<std::size_t>(n);
  f_buf_.resize(static_cast<std::size_t>(nthreads));
  t_buf_.resize(static_cast<std::size_t>(nthreads));
  if (Stress) {
    sc_buf_.resize(static_cast<std::size_t>(nthreads));
    sl_buf_.resize(static_cast<std::size_t>(nthreads));
  }
  const bool split = Lub && squeeze_split_;
  const bool ambient = Lub && lub_->ambient_strain;
  const Flow& flow = scene.flow();
  sq_buf_.resize(static_cast<std::size_t>(nthreads));
  // Interaction range of a pair: lubrication reaches h_out a', contact only touching pairs.
  const double gap_rel = Lub ? lub_->h_out : 0.0;
  const FastImage image(box);
  const double le_velocity = box.le_velocity();

  Mat3 wc_total = Mat3::Zero(), wl_total = Mat3::Zero();
  Index contacts_total = 0;

#pragma omp parallel num_threads(nthreads)
  {
    const int tid = omp_get_thread_num();
    const int team = omp_get_num_threads();
    Vec3* f = p.f.data();
    Vec3* t = p.t.data();
    Mat3* sc = p.stress_contact.data();
    Mat3* sl = p.stress_lubrication.data();
    if (tid > 0) {
      auto& fb = f_buf_[static_cast<std::size_t>(tid)];
      auto& tb = t_buf_[static_cast<std::size_t>(tid)];
      fb.assign(un, Vec3::Zero());
      tb.assign(un, Vec3::Zero());
      f = fb.data();
      t = tb.data();
      if (Stress) {
        auto& scb = sc_buf_[static_cast<std::size_t>(tid)];
        auto& slb = sl_buf_[static_cast<std::size_t>(tid)];
        scb.assign(un, Mat3::Zero());
        slb.assign(un, Mat3::Zero());
        sc = scb.data();
        sl = slb.data();
      }
    }
    // This thread's squeeze list is filled in a local vector (its buffer moved in and out):
    // the vector headers in sq_buf_ share a cache line, and push_back on them from two
    // threads made the split pair loop slower on 2 threads than on 1 (false sharing).
    std::vector<SqueezePair> squeeze;
    squeeze.swap(sq_buf_[static_cast<std::size_t>(tid)]);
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
          if (Contact) state[k].setZero();
          if (split) impulse[k] = impulse_before[k] = 0;  // out of range: no warm start later
          continue;
        }
        PairGeometry g = pair_shape(d, std::sqrt(r2), ai, aj);
        // The velocities are needed by every kernel but the split squeeze: a lubricated pair
        // that is not in contact costs only its shape when the squeeze is split and the log
        // term is off (the common case of the implicit integrator).
        const bool touching = Contact && g.h < 0;
        if (!split || (Lub && lub_->log_term) || touching) {
          Vec3 dv = p.v[j] - vi;
          dv.x() -= ky * le_velocity;
          add_pair_velocity(g, dv, wi, p.w[j]);
        }
        if constexpr (Lub) {
          const double h_eff = effective_gap(*lub_, g);
          // n.E.n of the imposed flow at the pair's mid-point (ambient-strain form only).
          const double nEn =
              ambient ? normal_strain_rate(g.n, flow.dux_dy(xi.y() + 0.5 * d.y())) : 0.0;
          if (split) {
            const double zeta = squeeze_coefficient(lub_->eta, ai, aj, h_eff);
            const double shift = -ky * le_velocity * g.n.x() - (ambient ? g.h * nEn : 0.0);
            squeeze.push_back(SqueezePair{static_cast<std::int32_t>(i),
                                          static_cast<std::int32_t>(j), k, g.n, g.r, zeta, shift});
          }
          if (!split || lub_->log_term) {
            PairForce lub;
            if (!split) squeeze_force(*lub_, g, h_eff, nEn, lub);
            if (lub_->log_term) log_shear_force(*lub_, g, h_eff, lub);
            fi_sum += lub.f_i;
            f[j] -= lub.f_i;
            add_outer(wl, d, lub.f_i);
            if (lub_->log_term) {
              ti_sum += lub.torque_i;
              t[j] += lub.torque_j;
            }
            if constexpr (Stress) {
              const Mat3 half = 0.5 * d * lub.f_i.transpose();
              sl[i] += half;
              sl[j] += half;
            }
          }
        }
        if constexpr (Contact) {
          if (touching) {
            PairForce con;
            hookean_contact_force(*contact_, g, dt, state[k], con);
            ++contacts;
            fi_sum += con.f_i;
            f[j] -= con.f_i;
            ti_sum += con.torque_i;
            t[j] += con.torque_j;
            add_outer(wc, d, con.f_i);
            if constexpr (Stress) {
              const Mat3 half = 0.5 * d * con.f_i.transpose();
              sc[i] += half;
              sc[j] += half;
            }
          } else {
            state[k].setZero();  // separated: the spring is forgotten (as the kernel does)
          }
        }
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
    if (split && team == 1) squeeze_pairs_.swap(squeeze);  // no copy; buffers keep capacity
    sq_buf_[static_cast<std::size_t>(tid)].swap(squeeze);
    if (team > 1) {
#pragma omp barrier
      // The squeeze pairs of all threads in thread order, each thread copying its own part.
      if (split) {
#pragma omp single
        {
          std::size_t total = 0;
          for (const auto& b : sq_buf_) total += b.size();
          squeeze_pairs_.resize(total);
        }
        std::size_t at = 0;
        for (int b = 0; b < tid; ++b) at += sq_buf_[static_cast<std::size_t>(b)].size();
        const auto& mine = sq_buf_[static_cast<std::size_t>(tid)];
        std::copy(mine.begin(), mine.end(),
                  squeeze_pairs_.begin() + static_cast<std::ptrdiff_t>(at));
      }
#pragma omp for schedule(static)
      for (Index i = 0; i < n; ++i) {
        for (int b = 1; b < team; ++b) {
          const auto ub = static_cast<std::size_t>(b);
          p.f[i] += f_buf_[ub][static_cast<std::size_t>(i)];
          p.t[i] += t_buf_[ub][static_cast<std::size_t>(i)];
          if (Stress) {
            p.stress_contact[i] += sc_buf_[ub][static_cast<std::size_t>(i)];
            p.stress_lubrication[i] += sl_buf_[ub][static_cast<std::size_t>(i)];
          }
        }
      }
    }
  }
  if (!split) squeeze_pairs_.clear();
  scene.sums.virial_contact += wc_total;
  scene.sums.virial_lubrication += wl_total;
  scene.sums.contacts += contacts_total;
}

}  // namespace densus
