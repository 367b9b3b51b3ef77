// Regularised pairwise lubrication (SPEC §3.2, paper Eqs. 3-4). Pure kernels: no state.
//
// The squeeze and the log shear parts are separate kernels because they are integrated
// differently: the explicit integrator applies both as forces; the splitting integrators
// (integrate/lubrication_splitting.hpp) apply the log part as a force and integrate the
// stiff squeeze part pair by pair, unconditionally stable.
#pragma once

#include <cmath>

#include "core/errors.hpp"
#include "forces/pair_geometry.hpp"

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

}  // namespace densus
