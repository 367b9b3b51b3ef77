#include "setup/packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "core/neighbour_list.hpp"
#include "core/particles.hpp"
#include "setup/fire.hpp"

namespace densus {

namespace {

double sphere_volume(double a) { return 4.0 / 3.0 * pi * a * a * a; }

double mean_volume(const PackingParams& p) {
  return 0.5 * (sphere_volume(p.radius_small) + sphere_volume(p.radius_small * p.size_ratio));
}

// FIRE minimisation at fixed radius scale until the worst relative overlap is below tol.
// Returns iterations used; throws if the budget runs out.
int fire_relax(Particles& p, const Box& box, NeighbourList& nl, double scale, double tol,
               int budget, double phi_stage) {
  const int used = packing_detail::fire_minimise(
      p.x.size(),
      [&](std::vector<Vec3>& f) {
        if (nl.needs_rebuild(p, box)) nl.build(p, box);
        return packing_detail::overlap_forces(p, box, nl, scale, f);
      },
      [&](const std::vector<Vec3>& v, double dt) {
        for (std::size_t i = 0; i < v.size(); ++i) {
          p.x[i] += v[i] * dt;
          Vec3 dummy = Vec3::Zero();
          box.wrap(p.x[i], dummy, p.image[i]);
        }
      },
      tol, budget);
  if (used >= 0) return used;
  std::ostringstream s;
  s << "packing did not relax at phi = " << phi_stage << " within the iteration budget (" << budget
    << "): the target is too close to jamming for this packer; use phi <= "
    << PackingParams::max_phi();
  throw InputError(s.str());
}

}  // namespace

void PackingParams::validate() const {
  require(std::isfinite(phi) && phi > 0 && phi <= max_phi(), "phi", phi,
          "in (0, " + std::to_string(max_phi()) + "] (the packer's reach for bidisperse spheres)");
  require_positive("radius_small", radius_small);
  require(std::isfinite(size_ratio) && size_ratio >= 1, "size_ratio", size_ratio, ">= 1");
  require(std::isfinite(inflate) && inflate > 0 && inflate < 0.1, "inflate", inflate,
          "in (0, 0.1)");
  require(max_iterations > 0, "max_iterations", max_iterations, ">= 1");
}

Index particles_for_phi(const Box& box, const PackingParams& params) {
  params.validate();
  const auto n = static_cast<Index>(std::llround(params.phi * box.volume() / mean_volume(params)));
  require(n >= 2, "phi * box volume", params.phi * box.volume(),
          "large enough to hold at least 2 particles");
  return n;
}

Box box_for_particles(Index n, const PackingParams& params, const Vec3& aspect) {
  params.validate();
  require(n >= 2, "n_particles", static_cast<double>(n), ">= 2");
  for (int d = 0; d < 3; ++d) require_positive("box aspect", aspect[d]);
  const double volume = static_cast<double>(n) * mean_volume(params) / params.phi;
  const double unit = std::cbrt(volume / aspect.prod());
  return Box(unit * aspect.x(), unit * aspect.y(), unit * aspect.z());
}

Packing random_packing(const Box& box, Index n, const PackingParams& params) {
  params.validate();
  require(n >= 2, "n_particles", static_cast<double>(n), ">= 2");
  Packing out;
  out.box = box;
  Particles p;
  p.reserve(n);
  std::mt19937_64 rng(params.seed);
  std::uniform_real_distribution<double> ux(0, box.edges().x()), uy(0, box.edges().y()),
      uz(0, box.edges().z());
  const Index n_large = n / 2;
  double solid = 0;
  for (Index i = 0; i < n; ++i) {
    const bool large = i >= n - n_large;
    const double a = large ? params.radius_small * params.size_ratio : params.radius_small;
    const Vec3 r(ux(rng), uy(rng), uz(rng));
    p.add(r, a, 1.0, large ? 1 : 0);
    solid += sphere_volume(a);
  }
  out.phi = solid / box.volume();
  require(out.phi <= PackingParams::max_phi(), "phi (from n and box)", out.phi,
          "<= " + std::to_string(PackingParams::max_phi()));

  // Growth schedule in volume fraction, then the final inflated stage.
  const double final_scale = 1 + params.inflate;
  std::vector<double> stages;
  for (double s = 0.40; s < out.phi - 1e-9; s += 0.03) stages.push_back(s);
  NeighbourList nl(0.3 * params.radius_small, 0.0);
  int used = 0;
  for (double s : stages) {
    const double scale = std::cbrt(s / out.phi) * final_scale;
    used += fire_relax(p, box, nl, scale, 1e-2, params.max_iterations - used, s);
  }
  // Converge at the inflated size: worst inflated overlap < inflate/2 relative, so every true
  // gap is at least (inflate/2) (a_i + a_j) >= inflate * a'.
  used += fire_relax(p, box, nl, final_scale, 0.5 * params.inflate / final_scale,
                     params.max_iterations - used, out.phi);
  out.iterations = used;
  // Particles in spatial order (slabs in y, then z, then x): neighbours then sit close in
  // memory, which keeps the pair loop's scattered reads in cache for large N. Simple shear
  // only moves particles along x within their slabs, so the order stays good through a run.
  const double slab = 2 * params.radius_small * params.size_ratio;
  auto cell = [&](double v) { return static_cast<long>(std::floor(v / slab)); };
  std::vector<Index> order(static_cast<std::size_t>(p.size()));
  for (Index i = 0; i < p.size(); ++i) order[static_cast<std::size_t>(i)] = i;
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) {
    const Vec3 &xa = p.x[a], &xb = p.x[b];
    const long ya = cell(xa.y()), yb = cell(xb.y());
    if (ya != yb) return ya < yb;
    const long za = cell(xa.z()), zb = cell(xb.z());
    if (za != zb) return za < zb;
    return xa.x() < xb.x();
  });
  for (const Index i : order) {
    out.x.push_back(p.x[i]);
    out.radius.push_back(p.radius[i]);
    out.species.push_back(p.species[i]);
  }
  // Check the claim on the true radii.
  nl.build(p, box);
  out.min_gap = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < p.size(); ++i)
    for (std::int64_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
      const Index j = nl.partners()[k];
      Vec3 d = p.x[j] - p.x[i];
      box.minimum_image(d);
      out.min_gap = std::min(out.min_gap, d.norm() - p.radius[i] - p.radius[j]);
    }
  return out;
}

}  // namespace densus
