// Regularised pairwise lubrication (SPEC §3.2, paper Eqs. 3-4). Pure kernel: no state.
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
inline double shear_log_coefficient(double eta, double ai, double aj, double a_min, double h_eff) {
  const double s = ai + aj;
  const double shape = 4 * ai * aj * (2 * ai * ai + ai * aj + 2 * aj * aj) / (15 * s * s * s);
  return 6 * pi * eta * shape * std::log(a_min / h_eff);
}

// Adds the lubrication force on i and the torques; returns false when beyond h_out.
inline bool lubrication_force(const LubricationParams& p, const PairGeometry& g, PairForce& out) {
  if (g.h > p.h_out * g.a_min) return false;
  const double h_eff = std::max(g.h, p.h_c * g.a_min);
  out.f_i += squeeze_coefficient(p.eta, g.ai, g.aj, h_eff) * g.vn * g.n;
  if (p.log_term) {
    const Vec3 ft = shear_log_coefficient(p.eta, g.ai, g.aj, g.a_min, h_eff) * g.vt;
    out.f_i += ft;
    const Vec3 arm = g.n.cross(ft);
    out.torque_i += g.ai * arm;
    out.torque_j += g.aj * arm;
  }
  return true;
}

}  // namespace densus
