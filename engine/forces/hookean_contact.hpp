// Hookean contact with a tangential spring and a Coulomb cap (SPEC §3.3). Pure kernel: the
// spring xi is passed in and out; the pair loop stores it between steps.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "core/pair_state.hpp"
#include "core/time_step.hpp"
#include "forces/pair_geometry.hpp"
#include "forces/pair_law.hpp"
#include "params/model.hpp"

namespace densus {

struct ContactParams {
  double k_n = model::contact_stiffness;  // normal stiffness
  double k_t = model::contact_stiffness;  // tangential stiffness
  double mu_p = 0.0;  // interparticle (Coulomb) friction coefficient; 0 = frictionless

  void validate() const {
    require_positive("k_n", k_n);
    require_non_negative("k_t", k_t);
    require_non_negative("mu_p", mu_p);
  }
};

// Adds the contact force on i and its torques, updates the spring xi over one step dt.
// Returns true when the pair is in contact (h < 0); otherwise forgets xi.
inline bool hookean_contact_force(const ContactParams& p, const PairGeometry& g, double dt,
                                  Vec3& xi, PairForce& out) {
  if (g.h >= 0) {
    xi.setZero();
    return false;
  }
  const double delta = -g.h;
  out.f_i -= p.k_n * delta * g.n;
  if (p.mu_p <= 0 || p.k_t <= 0) {
    xi.setZero();
    return true;
  }
  // Keep the spring in the current tangent plane: the pair has rotated since last step.
  const double len2 = xi.squaredNorm();
  if (len2 > 0) {
    xi -= xi.dot(g.n) * g.n;
    const double now2 = xi.squaredNorm();
    if (now2 > 0) xi *= std::sqrt(len2 / now2);
  }
  xi += g.vt * dt;
  const double cap = p.mu_p * p.k_n * delta;
  const double ft_norm = p.k_t * xi.norm();
  if (ft_norm > cap) xi *= cap / ft_norm;  // slide: spring stretched to the Coulomb cap
  const Vec3 ft = p.k_t * xi;
  out.f_i += ft;
  const Vec3 arm = g.n.cross(ft);
  out.torque_i += g.ai * arm;
  out.torque_j += g.aj * arm;
  return true;
}

// The contact law in the fused loop's form (forces/pair_law.hpp, PairLane): the steps of
// hookean_contact_force with selects instead of branches (touch: the pair overlaps).
struct HookeanContactLane {
  static constexpr bool kForce = true;
  static constexpr bool kSqueeze = false;
  double k_n, k_t, mu_p;
  double friction;  // 1 with a tangential spring (mu_p > 0 and k_t > 0), else 0

  DENSUS_PAIR_KERNEL double operator()(const PairLane& g, const LaneStep& st, bool touch,
                                       double& sx, double& sy, double& sz, LaneForce& out) const {
    const double nx = g.nx, ny = g.ny, nz = g.nz;
    const double delta = -g.h;
    const double fn = touch ? -k_n * delta : 0.0;
    const double len2 = sx * sx + sy * sy + sz * sz;
    const double sn = sx * nx + sy * ny + sz * nz;
    sx -= sn * nx;
    sy -= sn * ny;
    sz -= sn * nz;
    const double now2 = sx * sx + sy * sy + sz * sz;
    const double keep_all = std::sqrt(len2 / (now2 > 0 ? now2 : 1.0));
    const double keep = now2 > 0 ? keep_all : 1.0;
    sx = sx * keep + g.vtx * st.dt;
    sy = sy * keep + g.vty * st.dt;
    sz = sz * keep + g.vtz * st.dt;
    const double cap = mu_p * k_n * delta;
    const double ft_norm = k_t * std::sqrt(sx * sx + sy * sy + sz * sz);
    const double slide_all = cap / (ft_norm > 0 ? ft_norm : 1.0);
    const double slide = ft_norm > cap ? slide_all : 1.0;
    const double spring = (touch & (friction > 0)) ? slide : 0.0;
    sx *= spring;
    sy *= spring;
    sz *= spring;
    const double tcx = k_t * sx, tcy = k_t * sy, tcz = k_t * sz;
    out.fx = fn * nx + tcx;
    out.fy = fn * ny + tcy;
    out.fz = fn * nz + tcz;
    out.gx = tcx;
    out.gy = tcy;
    out.gz = tcz;
    return touch ? 1.0 : 0.0;
  }
};

// The contact law of the pair loop (forces/pair_law.hpp): the spring is the pair's history.
struct HookeanContactLaw {
  ContactParams p;
  double dt_factor = 1.0;  // scales the contact limit of the time step (split squeeze)
  void follow(const SqueezeSplit& s) { dt_factor = s.on ? s.contact_dt_factor : 1.0; }

  static constexpr PairRange kRange = PairRange::touching;
  static constexpr StressPart kStress = StressPart::contact;
  static constexpr bool kHistory = true;
  static constexpr bool kContact = true;
  bool needs_velocity() const { return true; }
  bool torques() const { return true; }

  DENSUS_PAIR_KERNEL bool force(const PairGeometry& g, const PairSite& s, Vec3& xi,
                                PairForce& out) const {
    hookean_contact_force(p, g, s.step.dt, xi, out);
    return true;
  }

  // The fused loop's kernel (HookeanContactLane).
  template <class F>
  bool with_lane(F&& f) const {
    f(HookeanContactLane{p.k_n, p.k_t, p.mu_p, (p.mu_p > 0 && p.k_t > 0) ? 1.0 : 0.0});
    return true;
  }

  // radii: the distinct radii present, ascending.
  void add_time_step_limits(const std::vector<double>& radii, double rho,
                            TimeStepLimits& lim) const {
    const double m_min = sphere_mass(rho, radii.front());
    lim.contact =
        std::min(lim.contact, dt_factor * TimeStepConstants::c_contact * std::sqrt(m_min / p.k_n));
  }
};
static_assert(PairLaw<HookeanContactLaw>);

}  // namespace densus
