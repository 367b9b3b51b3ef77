// Geometry of one pair, computed once and shared by every pair kernel (SPEC §2).
#pragma once

#include <algorithm>
#include <cmath>

#include "core/types.hpp"

namespace densus {

struct PairGeometry {
  Vec3 n;         // unit vector from i to j
  double r;       // centre distance |r_ij|
  double h;       // surface gap r - a_i - a_j (< 0: overlap)
  double ai, aj;  // radii
  double a_min;   // a' = min(a_i, a_j)
  double vn;      // (v_ij . n): normal relative velocity of j's surface w.r.t. i's
  Vec3 vt;        // tangential part of v_ij
};

// d = r_j - r_i (minimum image), dv = u_j - u_i (image velocity included).
inline PairGeometry make_pair_geometry(const Vec3& d, double r, const Vec3& dv, double ai,
                                       double aj, const Vec3& wi, const Vec3& wj) {
  PairGeometry g;
  g.r = r;
  g.n = d * (1.0 / r);  // one division, not three
  g.ai = ai;
  g.aj = aj;
  g.h = r - ai - aj;
  g.a_min = std::min(ai, aj);
  const Vec3 v = dv - (ai * wi + aj * wj).cross(g.n);
  g.vn = v.dot(g.n);
  g.vt = v - g.vn * g.n;
  return g;
}

// What one pair kernel adds: force on i (j gets -f_i) and the torques on i and j.
struct PairForce {
  Vec3 f_i = Vec3::Zero();
  Vec3 torque_i = Vec3::Zero();
  Vec3 torque_j = Vec3::Zero();
};

}  // namespace densus
