// Pieces shared by the sphere packer (packing.cpp) and the rod packer (rod_packing.cpp):
// harmonic overlap forces and a generic FIRE minimiser (Bitzek et al., PRL 97, 170201 (2006)).
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/box.hpp"
#include "core/neighbour_list.hpp"
#include "core/particles.hpp"

namespace densus::packing_detail {

// Harmonic overlap forces U = 1/2 sum max(0, scale (a_i + a_j) - r_ij)^2 over the listed
// pairs (members of one body are never listed); returns the largest overlap relative to
// (a_i + a_j) * scale.
inline double overlap_forces(const Particles& p, const Box& box, const NeighbourList& nl,
                             double scale, std::vector<Vec3>& f) {
  std::fill(f.begin(), f.end(), Vec3::Zero());
  double worst = 0;
  const auto& off = nl.offsets();
  const auto& nb = nl.partners();
  for (Index i = 0; i < p.size(); ++i) {
    for (std::int64_t k = off[i]; k < off[i + 1]; ++k) {
      const Index j = nb[k];
      Vec3 d = p.x[j] - p.x[i];
      box.minimum_image(d);
      const double sum = scale * (p.radius[i] + p.radius[j]);
      const double r2 = d.squaredNorm();
      if (r2 >= sum * sum) continue;
      const double r = std::sqrt(r2);
      const double overlap = sum - r;
      worst = std::max(worst, overlap / sum);
      const Vec3 fij = overlap * d / std::max(r, 1e-12);  // pushes j away from i
      f[j] += fij;
      f[i] -= fij;
    }
  }
  return worst;
}

// FIRE on n generalised Vec3 degrees of freedom with unit masses. forces(f) fills the
// generalised forces and returns the convergence measure; move(v, dt) advances the
// coordinates by v dt. Stops when the measure is below tol; returns the iterations used,
// or -1 when the budget runs out.
template <class Forces, class Move>
int fire_minimise(std::size_t n, Forces&& forces, Move&& move, double tol, int budget) {
  const double dt_max = 0.2, f_inc = 1.1, f_dec = 0.5, alpha0 = 0.1, f_alpha = 0.99;
  const int n_min = 5;
  double dt = 0.05, alpha = alpha0;
  int since_negative = 0;
  std::vector<Vec3> f(n);
  std::vector<Vec3> v(n, Vec3::Zero());
  for (int it = 0; it < budget; ++it) {
    const double worst = forces(f);
    if (worst < tol) return it;
    double power = 0, vnorm2 = 0, fnorm2 = 0;
    for (std::size_t i = 0; i < n; ++i) {
      power += f[i].dot(v[i]);
      vnorm2 += v[i].squaredNorm();
      fnorm2 += f[i].squaredNorm();
    }
    const double mix = fnorm2 > 0 ? std::sqrt(vnorm2 / fnorm2) : 0;
    for (std::size_t i = 0; i < n; ++i) v[i] = (1 - alpha) * v[i] + alpha * mix * f[i];
    if (power > 0) {
      if (++since_negative > n_min) {
        dt = std::min(dt * f_inc, dt_max);
        alpha *= f_alpha;
      }
    } else {
      since_negative = 0;
      dt *= f_dec;
      alpha = alpha0;
      std::fill(v.begin(), v.end(), Vec3::Zero());
    }
    for (std::size_t i = 0; i < n; ++i) v[i] += f[i] * dt;  // unit masses
    move(v, dt);
  }
  return -1;
}

}  // namespace densus::packing_detail
