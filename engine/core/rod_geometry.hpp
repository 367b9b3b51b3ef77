// Geometry of a rod: n_s equal spheres of radius a on a line, centre spacing s (SPEC §3.4).
//
// Body frame: the rod axis is e_x, the centre of mass at the origin, member m (0-based) at
// x_m = (m - (n_s - 1)/2) s. Length L = 2a + (n_s - 1) s, aspect ratio AR = L / (2a).
//
// Union volume, centre of mass and inertia tensor are EXACT (to rounding, ~1e-15 relative):
// the union is axisymmetric and its cross-section at axial position x is a disk of radius
// rho(x) with rho^2 = max_m (a^2 - (x - x_m)^2) = a^2 - (x - x_nearest)^2 (equal radii: the
// nearest centre wins). Between breakpoints (x_m +- a and the midpoints between neighbours)
// the integrands pi rho^2, pi rho^4 / 2 (axial moment) and pi rho^2 (rho^2/4 + x^2)
// (transverse moment) are polynomials of degree <= 4 in x, which 3-point Gauss-Legendre
// integrates exactly (exact through degree 5).
#pragma once

#include <vector>

#include "core/types.hpp"

namespace densus {

struct RodShape {
  int n_s = 3;         // number of member spheres (>= 1; 1 is a sphere)
  double radius = 1;   // a
  double spacing = 1;  // s, in (0, 2a]: the spheres overlap or touch, so the rod is connected

  // Presets of the paper: AR 1.5 (n_s = 2, s = a), AR 2 (3, a), AR 3 (5, a); any other AR
  // that (AR - 1) * 2 is a whole number of spacings a is accepted too. Throws otherwise.
  static RodShape preset(double aspect_ratio, double radius = 1.0);

  double length() const { return 2 * radius + (n_s - 1) * spacing; }
  double aspect_ratio() const { return length() / (2 * radius); }
  void validate() const;
  // Body-frame member centres (x_m, 0, 0), centre of mass at the origin.
  std::vector<Vec3> member_offsets() const;
};

struct RodProperties {
  double volume = 0;              // union volume (overlaps counted once)
  double mass = 0;                // rho * volume
  double inertia_axial = 0;       // moment about the rod axis through the centre of mass
  double inertia_transverse = 0;  // moment about an axis perpendicular to it, through the COM
  // Principal moments in the body frame (axis e_x): (axial, transverse, transverse).
  Vec3 principal() const { return {inertia_axial, inertia_transverse, inertia_transverse}; }
};

RodProperties rod_properties(const RodShape& shape, double rho);

}  // namespace densus
