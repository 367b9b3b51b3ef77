// Regularised pairwise lubrication (SPEC §3.2, paper Eqs. 3-4). Pure kernels: no state.
//
// The squeeze and the log shear parts are separate kernels because they are integrated
// differently: the explicit integrator applies both as forces; the splitting integrators
// (integrate/lubrication_splitting.hpp) apply the log part as a force and integrate the
// stiff squeeze part pair by pair, unconditionally stable.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/errors.hpp"
#include "core/flow.hpp"
#include "core/pair_state.hpp"
#include "core/time_step.hpp"
#include "forces/pair_geometry.hpp"
#include "forces/pair_law.hpp"

namespace densus {

struct LubricationParams {
  double eta = 1.0;      // fluid viscosity
  double h_c = 1e-3;     // inner cut-off, units of a' = min(a_i, a_j): h_eff = max(h, h_c a')
  double h_out = 0.5;    // outer cut-off, units of a': no force for h > h_out a'
  bool log_term = true;  // tangential ln(a'/h) term
  // LAMMPS lubricate/poly's form (SPEC §3.2 variant): squeeze velocity taken relative to the
  // imposed strain across the gap, v_n - h n.E.n. Off: the paper's form.
  bool ambient_strain = false;

  void validate() const {
    require_positive("lubrication eta", eta);
    require(std::isfinite(h_c) && h_c > 0 && h_c < h_out, "lubrication h_c", h_c,
            "in (0, h_out) (units of min radius)");
    require(std::isfinite(h_out) && h_out > 0, "lubrication h_out", h_out,
            "finite and > 0 (units of min radius)");
  }
};

// Squeeze resistance 6 pi eta (a_i a_j / (a_i + a_j))^2 / h_eff: symmetric in i and j.
inline double squeeze_coefficient(double eta, double ai, double aj, double h_eff) {
  // (a_i a_j)^2 / ((a_i + a_j)^2 h_eff): one division on the pair loop's critical path.
  const double prod = ai * aj, sum = ai + aj;
  return 6 * pi * eta * prod * prod / (sum * sum * h_eff);
}

// Log shear resistance. SPEC: 6 pi eta a_i * 4 b (2 + b + 2 b^2) / (15 (1 + b)^3), b = a_j/a_i.
// Multiplied out this is 6 pi eta * 4 a_i a_j (2 a_i^2 + a_i a_j + 2 a_j^2) / (15 (a_i+a_j)^3),
// symmetric in i and j, so the pair force obeys Newton's third law for unequal radii.
// shear_log_shape is the coefficient without its ln(a'/h_eff) factor.
inline double shear_log_shape(double eta, double ai, double aj) {
  const double s = ai + aj;
  return 6 * pi * eta * 4 * ai * aj * (2 * ai * ai + ai * aj + 2 * aj * aj) / (15 * s * s * s);
}
inline double shear_log_coefficient(double eta, double ai, double aj, double a_min, double h_eff) {
  return shear_log_shape(eta, ai, aj) * std::log(a_min / h_eff);
}

// True when the pair is within the lubrication range h <= h_out a'.
inline bool in_lubrication_range(const LubricationParams& p, const PairGeometry& g) {
  return g.h <= p.h_out * g.a_min;
}

inline double effective_gap(const LubricationParams& p, const PairGeometry& g) {
  return std::max(g.h, p.h_c * g.a_min);
}

// The squeeze velocity the force acts on: v_n, or v_n - h n.E.n with ambient_strain, where
// nEn = n.E.n of the imposed flow at the pair (simple shear: gammadot n_x n_y) and h the true
// gap (as LAMMPS lubricate/poly).
inline double squeeze_velocity(const LubricationParams& p, const PairGeometry& g, double nEn) {
  return p.ambient_strain ? g.vn - g.h * nEn : g.vn;
}

// n.E.n of U = U_x(y) x^ with local shear rate dU_x/dy: E_xy = E_yx = rate / 2.
inline double normal_strain_rate(const Vec3& n, double dux_dy) { return dux_dy * n.x() * n.y(); }

// Squeeze force on i: zeta(h_eff) (v_n [- h n.E.n]) n.
inline void squeeze_force(const LubricationParams& p, const PairGeometry& g, double h_eff,
                          double nEn, PairForce& out) {
  out.f_i += squeeze_coefficient(p.eta, g.ai, g.aj, h_eff) * squeeze_velocity(p, g, nEn) * g.n;
}

// Log shear force on i and the torques at the contact-point lever arms.
inline void log_shear_force(const LubricationParams& p, const PairGeometry& g, double h_eff,
                            PairForce& out) {
  const Vec3 ft = shear_log_coefficient(p.eta, g.ai, g.aj, g.a_min, h_eff) * g.vt;
  out.f_i += ft;
  const Vec3 arm = g.n.cross(ft);
  out.torque_i += g.ai * arm;
  out.torque_j += g.aj * arm;
}

// Adds the whole lubrication force on i and the torques; returns false when beyond h_out.
// nEn: n.E.n of the imposed flow at the pair (used only with ambient_strain).
inline bool lubrication_force(const LubricationParams& p, const PairGeometry& g, PairForce& out,
                              double nEn = 0.0) {
  if (!in_lubrication_range(p, g)) return false;
  const double h_eff = effective_gap(p, g);
  squeeze_force(p, g, h_eff, nEn, out);
  if (p.log_term) log_shear_force(p, g, h_eff, out);
  return true;
}

// The lubrication law in the fused loop's form (forces/pair_law.hpp, PairLane): the same
// operations as squeeze_coefficient, shear_log_shape and LubricationLaw::force, in the same
// order, with selects for the range. Log: the log term; Split: the squeeze is listed
// (zeta, shift), not applied. No ambient-strain form (LubricationLaw::with_lane).
template <bool Log, bool Split>
struct LubricationLane {
  static constexpr bool kForce = !Split || Log;
  static constexpr bool kSqueeze = Split;
  double six_pi_eta;  // 6 pi eta
  double h_c;         // gap floor, units of a'

  DENSUS_PAIR_KERNEL double operator()(const PairLane& g, const LaneStep& st, bool in,
                                       LaneForce& out) const {
    const double floor = h_c * g.a_min;
    const double h_eff = g.h > floor ? g.h : floor;
    const double zeta = six_pi_eta * g.prod * g.prod / (g.sum * g.sum * h_eff);
    const double squeeze = (in && !Split) ? zeta * g.vn : 0.0;
    double tlx = 0, tly = 0, tlz = 0;
    if constexpr (Log) {
      const double ai = g.ai, aj = g.aj, sum = g.sum;
      const double shape =
          six_pi_eta * 4 * ai * aj * (2 * ai * ai + ai * aj + 2 * aj * aj) / (15 * sum * sum * sum);
      const double c_all = shape * std::log(g.a_min / h_eff);
      const double c = in ? c_all : 0.0;
      tlx = c * g.vtx;
      tly = c * g.vty;
      tlz = c * g.vtz;
    }
    out.fx = squeeze * g.nx + tlx;
    out.fy = squeeze * g.ny + tly;
    out.fz = squeeze * g.nz + tlz;
    out.gx = tlx;
    out.gy = tly;
    out.gz = tlz;
    if constexpr (Split) {
      out.zeta = zeta;
      out.shift = -g.ky * st.le_velocity * g.nx;  // j's image velocity along n
    }
    return in ? 1.0 : 0.0;
  }
};

// The lubrication law of the pair loop (forces/pair_law.hpp): squeeze and log shear, or, with
// the squeeze split (split = true: LubricationSplitting integrates it), the log shear alone
// while the lubricated pairs are listed as SqueezePairs (the law's integrator coupling).
struct LubricationLaw {
  LubricationParams p;
  bool split = false;

  static constexpr PairRange kRange = PairRange::gap;
  static constexpr StressPart kStress = StressPart::lubrication;
  static constexpr bool kHistory = false;
  static constexpr bool kContact = false;
  double reach() const { return p.h_out; }
  // A split squeeze needs only the pair's shape: a lubricated pair that is not in contact
  // costs only its shape when the log term is off (the common case of the implicit integrator).
  bool needs_velocity() const { return !split || p.log_term; }
  bool torques() const { return p.log_term; }
  // The integrator coupling: in split mode the loop lists the pair for LubricationSplitting
  // (squeeze_pair) instead of applying the squeeze force, and sums a force only with the log
  // term.
  bool lists_squeeze_pairs() const { return split; }
  void follow(const SqueezeSplit& s) { split = s.on; }  // the scene's integrator's request
  bool applies_force() const { return !split || p.log_term; }
  SqueezePair squeeze_pair(const PairGeometry& g, const PairSite& s) const {
    const double h_eff = effective_gap(p, g);
    const double shift =
        -s.ky * s.step.le_velocity * g.n.x() - (p.ambient_strain ? g.h * strain_rate(g, s) : 0.0);
    return SqueezePair{s.i,  s.j, s.slot, g.n, g.r, squeeze_coefficient(p.eta, g.ai, g.aj, h_eff),
                       shift};
  }

  // The fused loop's kernel (LubricationLane); the ambient-strain form is not in it.
  template <class F>
  bool with_lane(F&& f) const {
    if (p.ambient_strain) return false;
    const double six_pi_eta = 6 * pi * p.eta;
    if (split)
      p.log_term ? f(LubricationLane<true, true>{six_pi_eta, p.h_c})
                 : f(LubricationLane<false, true>{six_pi_eta, p.h_c});
    else
      p.log_term ? f(LubricationLane<true, false>{six_pi_eta, p.h_c})
                 : f(LubricationLane<false, false>{six_pi_eta, p.h_c});
    return true;
  }

  DENSUS_PAIR_KERNEL bool force(const PairGeometry& g, const PairSite& s, PairForce& out) const {
    const double h_eff = effective_gap(p, g);
    if (!split) squeeze_force(p, g, h_eff, p.ambient_strain ? strain_rate(g, s) : 0.0, out);
    if (p.log_term) log_shear_force(p, g, h_eff, out);
    return true;
  }
  // n.E.n of the imposed flow at the pair's mid-point (ambient-strain form only).
  static double strain_rate(const PairGeometry& g, const PairSite& s) {
    return normal_strain_rate(g.n, s.step.flow->dux_dy(s.xi.y() + 0.5 * s.d.y()));
  }
  // Beyond the range: no warm start for the pair's squeeze later.
  void forget(std::int64_t slot, const PairStep& step) const {
    if (split) step.impulse[slot] = step.impulse_before[slot] = 0;
  }

  // radii: the distinct radii present (bidisperse scenes have two): the limits depend on the
  // pair types.
  void add_time_step_limits(const std::vector<double>& radii, double rho,
                            TimeStepLimits& lim) const {
    for (double ai : radii)
      for (double aj : radii) {
        const double h_c = p.h_c * std::min(ai, aj);
        const double mi = sphere_mass(rho, ai), mj = sphere_mass(rho, aj);
        if (!split) {
          // Explicit squeeze: the relaxation of the normal relative velocity at h_c.
          const double m_eff = mi * mj / (mi + mj);
          const double zeta = squeeze_coefficient(p.eta, ai, aj, h_c);
          lim.lubrication =
              std::min(lim.lubrication, TimeStepConstants::c_lubrication * m_eff / zeta);
        }
        if (p.log_term) {
          // The log shear term stays explicit in every scheme: relaxation of the tangential
          // relative surface velocity, whose inverse effective mass counts the spins too
          // (1/m + a^2/I = 3.5/m for a solid sphere). About 2.5x above the implicit contact limit.
          const double inv_m_t =
              1 / mi + 1 / mj + ai * ai / (0.4 * mi * ai * ai) + aj * aj / (0.4 * mj * aj * aj);
          const double zeta_t = shear_log_coefficient(p.eta, ai, aj, std::min(ai, aj), h_c);
          lim.lubrication =
              std::min(lim.lubrication, TimeStepConstants::c_lubrication / (inv_m_t * zeta_t));
        }
      }
  }
};
static_assert(PairLaw<LubricationLaw>);

}  // namespace densus
