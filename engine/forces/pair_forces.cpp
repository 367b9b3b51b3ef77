#include "forces/pair_forces.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>

#include "core/scene.hpp"

namespace densus {

namespace {
double max_gap_rel(const std::optional<LubricationParams>& lub) {
  return lub ? lub->h_out : 0.0;  // contact alone needs only touching pairs
}
}  // namespace

PairForces::PairForces(std::optional<LubricationParams> lubrication,
                       std::optional<ContactParams> contact, double skin)
    : lub_(lubrication), contact_(contact), list_(skin, max_gap_rel(lubrication)) {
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
    lim.contact = std::min(lim.contact,
                           TimeStepConstants::c_contact * std::sqrt(m_min / contact_->k_n));
  }
  if (lub_) {
    for (double ai : radii)
      for (double aj : radii) {
        const double m_eff = mass(ai) * mass(aj) / (mass(ai) + mass(aj));
        const double zeta = squeeze_coefficient(lub_->eta, ai, aj, lub_->h_c * std::min(ai, aj));
        lim.lubrication = std::min(lim.lubrication, TimeStepConstants::c_lubrication * m_eff / zeta);
      }
  }
}

void PairForces::apply(Scene& scene) {
  if (!lub_ && !contact_) return;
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
  // Threads pay off only for larger systems; small ones run on one thread.
  const int nthreads = n >= kMinParallel ? omp_get_max_threads() : 1;
  const auto un = static_cast<std::size_t>(n);
  f_buf_.resize(static_cast<std::size_t>(nthreads));
  t_buf_.resize(static_cast<std::size_t>(nthreads));
  if (Stress) {
    sc_buf_.resize(static_cast<std::size_t>(nthreads));
    sl_buf_.resize(static_cast<std::size_t>(nthreads));
  }
  // Interaction range of a pair: lubrication reaches h_out a', contact only touching pairs.
  const double gap_rel = Lub ? lub_->h_out : 0.0;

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
    Mat3 wc = Mat3::Zero(), wl = Mat3::Zero();
    Index contacts = 0;

#pragma omp for schedule(static)
    for (Index i = 0; i < n; ++i) {
      const Vec3 xi = p.x[i], vi = p.v[i], wi = p.w[i];
      const double ai = p.radius[i];
      for (std::int64_t k = offsets[i]; k < offsets[i + 1]; ++k) {
        const Index j = partners[k];
        const double aj = p.radius[j];
        Vec3 d = p.x[j] - xi;
        const int ky = box.minimum_image(d);
        const double r2 = d.squaredNorm();
        const double reach = ai + aj + gap_rel * std::min(ai, aj);
        if (r2 >= reach * reach) {
          if (Contact) state[k].setZero();
          continue;
        }
        Vec3 dv = p.v[j] - vi;
        box.image_velocity(dv, ky);
        const PairGeometry g = make_pair_geometry(d, std::sqrt(r2), dv, ai, aj, wi, p.w[j]);
        PairForce lub, con;
        if constexpr (Lub) lubrication_force(*lub_, g, lub);
        if constexpr (Contact) {
          if (hookean_contact_force(*contact_, g, dt, state[k], con)) ++contacts;
        }
        const Vec3 fi = lub.f_i + con.f_i;
        f[i] += fi;
        f[j] -= fi;
        t[i] += lub.torque_i + con.torque_i;
        t[j] += lub.torque_j + con.torque_j;
        // W = r_ij (x) F_ij with F_ij = force on j = -f_i.
        const Mat3 wcp = -d * con.f_i.transpose();
        const Mat3 wlp = -d * lub.f_i.transpose();
        if constexpr (Contact) wc += wcp;
        if constexpr (Lub) wl += wlp;
        if constexpr (Stress) {
          sc[i] -= 0.5 * wcp;
          sc[j] -= 0.5 * wcp;
          sl[i] -= 0.5 * wlp;
          sl[j] -= 0.5 * wlp;
        }
      }
    }

#pragma omp critical
    {
      wc_total += wc;
      wl_total += wl;
      contacts_total += contacts;
    }
    if (team > 1) {
#pragma omp barrier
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
  scene.sums.virial_contact += wc_total;
  scene.sums.virial_lubrication += wl_total;
  scene.sums.contacts += contacts_total;
}

}  // namespace densus
