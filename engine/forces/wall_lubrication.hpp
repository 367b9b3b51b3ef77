// Regularised lubrication between a sphere and a plane (SPEC §3.2 with one radius infinite).
// Pure kernels: no state.
//
// The sphere-sphere terms of forces/lubrication.hpp in the limit a_j -> infinity at fixed
// a_i = a: the reduced radius a_i a_j / (a_i + a_j) -> a, so the squeeze resistance is
// 6 pi eta a^2 / h_eff; the log shear shape 4 b (2 + b + 2 b^2) / (15 (1 + b)^3) -> 8/15 for
// b = a_j / a_i -> infinity; a' = min(a_i, a_j) = a, so h_c and h_out are in units of the
// sphere's radius, and the gap is the distance from the centre to the plane minus a. The
// plane's surface velocity at the contact point plays the part of sphere j's.
//
// For a plane moving with a body (a host code's wall, a box face), the force on the plane is
// -f applied where the plane is met, x + (a + h) n (the foot of the perpendicular from the
// centre); its torque about the body's centre follows from there. The torque on the sphere
// uses the lever arm a, as a pair's does.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/time_step.hpp"
#include "forces/lubrication.hpp"
#include "forces/pair_law.hpp"

namespace densus {

struct PlaneGeometry {
  Vec3 n;                  // unit vector from the sphere's centre towards the plane
  double h;                // gap: distance from the centre to the plane minus a (< 0: overlap)
  double a;                // sphere radius
  double vn = 0;           // (v_rel . n): normal velocity of the plane w.r.t. the sphere surface
  Vec3 vt = Vec3::Zero();  // tangential part of v_rel
};

// The shape of a sphere (centre x, radius a) against the plane through `point` with unit
// normal `normal` (either side: n points from the centre towards the plane).
inline PlaneGeometry plane_shape(const Vec3& x, double a, const Vec3& point, const Vec3& normal) {
  PlaneGeometry g;
  const double d = (x - point).dot(normal);  // signed distance of the centre
  g.n = d >= 0 ? Vec3(-normal) : normal;
  g.h = std::abs(d) - a;
  g.a = a;
  return g;
}

// Adds the relative velocity of the plane's surface w.r.t. the sphere's at the contact point:
// u_plane (the plane's velocity there) - (v + a w x n), v and w the sphere's velocity and spin.
inline void add_plane_velocity(PlaneGeometry& g, const Vec3& u_plane, const Vec3& v,
                               const Vec3& w) {
  const Vec3 rel = u_plane - v - g.a * w.cross(g.n);
  g.vn = rel.dot(g.n);
  g.vt = rel - g.vn * g.n;
}

// Squeeze resistance of a sphere against a plane, 6 pi eta a^2 / h_eff: the limit of
// squeeze_coefficient for a_j -> infinity.
inline double wall_squeeze_coefficient(double eta, double a, double h_eff) {
  return 6 * pi * eta * a * a / h_eff;
}

// Log shear resistance without its ln(a/h_eff) factor: 6 pi eta a 8/15, the limit of
// shear_log_shape for a_j -> infinity.
inline double wall_shear_log_shape(double eta, double a) { return 6 * pi * eta * a * 8.0 / 15.0; }

inline bool in_wall_lubrication_range(const LubricationParams& p, const PlaneGeometry& g) {
  return g.h <= p.h_out * g.a;
}

inline double wall_effective_gap(const LubricationParams& p, const PlaneGeometry& g) {
  return std::max(g.h, p.h_c * g.a);
}

// What the kernel adds: the force and torque on the sphere (about its centre).
struct WallForce {
  Vec3 f = Vec3::Zero();
  Vec3 torque = Vec3::Zero();
};

// Adds the sphere-plane lubrication force on the sphere and its torque; returns false (and
// adds nothing) beyond h_out a. nEn: n.E.n of the imposed flow at the contact (used only with
// ambient_strain, as for a pair).
inline bool wall_lubrication_force(const LubricationParams& p, const PlaneGeometry& g,
                                   WallForce& out, double nEn = 0.0) {
  if (!in_wall_lubrication_range(p, g)) return false;
  const double h_eff = wall_effective_gap(p, g);
  const double vn = p.ambient_strain ? g.vn - g.h * nEn : g.vn;
  out.f += wall_squeeze_coefficient(p.eta, g.a, h_eff) * vn * g.n;
  if (p.log_term) {
    const Vec3 ft = wall_shear_log_shape(p.eta, g.a) * std::log(g.a / h_eff) * g.vt;
    out.f += ft;
    out.torque += g.a * g.n.cross(ft);  // lever arm a, as for a pair
  }
  return true;
}

// Stability limits of the explicit sphere-plane terms (SPEC §4's lubrication limit with the
// plane as an infinite mass): the squeeze, c_lubrication m / zeta(h_c a), half the limit of
// a pair of equal spheres of that radius (effective mass m/2, resistance a quarter); with the
// log term, the tangential relaxation, whose inverse mass counts the spin (1/m + a^2/I).
inline double wall_lubrication_time_step(const LubricationParams& p, double a, double rho) {
  const double m = sphere_mass(rho, a), h_c = p.h_c * a;
  double dt = TimeStepConstants::c_lubrication * m / wall_squeeze_coefficient(p.eta, a, h_c);
  if (p.log_term) {
    const double inv_m_t = 1 / m + a * a / (0.4 * m * a * a);
    const double zeta_t = wall_shear_log_shape(p.eta, a) * std::log(a / h_c);
    dt = std::min(dt, TimeStepConstants::c_lubrication / (inv_m_t * zeta_t));
  }
  return dt;
}

}  // namespace densus
