// Geometry of one pair, computed once and shared by every pair kernel (SPEC §2).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/types.hpp"

namespace densus {

struct PairGeometry {
  Vec3 n;                  // unit vector from i to j
  double r;                // centre distance |r_ij|
  double h;                // surface gap r - a_i - a_j (< 0: overlap)
  double ai, aj;           // radii
  double a_min;            // a' = min(a_i, a_j)
  double vn = 0;           // (v_ij . n): normal relative velocity of j's surface w.r.t. i's
  Vec3 vt = Vec3::Zero();  // tangential part of v_ij
};

// The shape of a pair, d = r_j - r_i (minimum image), r = |d|: everything but the velocities
// (vn, vt unset), which is all the split squeeze needs (forces/squeeze_pair.hpp).
inline PairGeometry pair_shape(const Vec3& d, double r, double ai, double aj) {
  PairGeometry g;
  g.r = r;
  g.n = d * (1.0 / r);  // one division, not three
  g.ai = ai;
  g.aj = aj;
  g.h = r - ai - aj;
  g.a_min = std::min(ai, aj);
  return g;
}

// Adds the relative velocity of j's surface w.r.t. i's at the contact point: dv = u_j - u_i
// (image velocity included), wi, wj the spins.
inline void add_pair_velocity(PairGeometry& g, const Vec3& dv, const Vec3& wi, const Vec3& wj) {
  const Vec3 v = dv - (g.ai * wi + g.aj * wj).cross(g.n);
  g.vn = v.dot(g.n);
  g.vt = v - g.vn * g.n;
}

inline PairGeometry make_pair_geometry(const Vec3& d, double r, const Vec3& dv, double ai,
                                       double aj, const Vec3& wi, const Vec3& wj) {
  PairGeometry g = pair_shape(d, r, ai, aj);
  add_pair_velocity(g, dv, wi, wj);
  return g;
}

// What one pair kernel adds: force on i (j gets -f_i) and the torques on i and j.
struct PairForce {
  Vec3 f_i = Vec3::Zero();
  Vec3 torque_i = Vec3::Zero();
  Vec3 torque_j = Vec3::Zero();
};

}  // namespace densus
