#include "setup/rod_packing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "core/neighbour_list.hpp"
#include "core/scene.hpp"
#include "setup/fire.hpp"

namespace densus {

namespace {

double sphere_volume(double a) { return 4.0 / 3.0 * pi * a * a * a; }
double rod_volume(const RodShape& s) { return rod_properties(s, 1.0).volume; }

double solid_volume(Index n_rods, const RodPackingParams& p) {
  return static_cast<double>(n_rods) * rod_volume(p.shape) +
         static_cast<double>(p.n_spheres) * sphere_volume(p.sphere_radius);
}

Quat random_orientation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double z = 2 * u(rng) - 1, phi = 2 * pi * u(rng);
  const double rxy = std::sqrt(std::max(0.0, 1 - z * z));
  const Vec3 axis(rxy * std::cos(phi), rxy * std::sin(phi), z);
  return Quat::FromTwoVectors(Vec3::UnitX(), axis);
}

// The packer's state: rods as rigid bodies (members in `p`, body >= 0) and free spheres.
struct Packer {
  const Box& box;
  const RodShape& shape;
  Index n_rods;
  Particles p;
  std::vector<Vec3> centre;
  std::vector<Quat> q;
  std::vector<Vec3> offsets;  // body frame, unscaled
  double arm = 1;             // lever of the rotational coordinate (unscaled)
  double scale = 1;           // of the radii (overlap test)
  double offset_scale = 1;    // of the member offsets: min(scale, 1), so that the final
                              // (inflated) stage has the true rod geometry and shrinking the
                              // radii afterwards only opens the gaps

  void place(Index b) {
    const Eigen::Matrix3d Q = q[b].toRotationMatrix();
    for (int k = 0; k < shape.n_s; ++k) {
      const Index i = b * shape.n_s + k;
      p.x[i] = centre[b] + offset_scale * (Q * offsets[k]);
      p.image[i].setZero();
      Vec3 dummy = Vec3::Zero();
      box.wrap(p.x[i], dummy, p.image[i]);
    }
  }
  void place_all() {
    for (Index b = 0; b < n_rods; ++b) place(b);
  }
  Index n_free() const { return p.size() - n_rods * shape.n_s; }
  Index free_index(Index k) const { return n_rods * shape.n_s + k; }
};

int relax(Packer& pk, NeighbourList& nl, double scale, double tol, int budget, double phi_stage) {
  pk.scale = scale;
  pk.offset_scale = std::min(scale, 1.0);
  pk.place_all();
  std::vector<Vec3> fm(pk.p.x.size());
  const Index nr = pk.n_rods, nf = pk.n_free();
  const auto dofs = static_cast<std::size_t>(2 * nr + nf);
  const double lever = pk.arm * pk.offset_scale;
  const int used = packing_detail::fire_minimise(
      dofs,
      [&](std::vector<Vec3>& f) {
        if (nl.needs_rebuild(pk.p, pk.box)) nl.build(pk.p, pk.box);
        const double worst = packing_detail::overlap_forces(pk.p, pk.box, nl, scale, fm);
        for (Index b = 0; b < nr; ++b) {
          const Eigen::Matrix3d Q = pk.q[b].toRotationMatrix();
          Vec3 F = Vec3::Zero(), T = Vec3::Zero();
          for (int k = 0; k < pk.shape.n_s; ++k) {
            const Vec3& fk = fm[static_cast<std::size_t>(b * pk.shape.n_s + k)];
            F += fk;
            T += (pk.offset_scale * (Q * pk.offsets[k])).cross(fk);
          }
          f[static_cast<std::size_t>(2 * b)] = F;
          f[static_cast<std::size_t>(2 * b + 1)] = T / lever;
        }
        for (Index k = 0; k < nf; ++k)
          f[static_cast<std::size_t>(2 * nr + k)] = fm[static_cast<std::size_t>(pk.free_index(k))];
        return worst;
      },
      [&](const std::vector<Vec3>& v, double dt) {
        for (Index b = 0; b < nr; ++b) {
          Vec3 dummy = Vec3::Zero();
          pk.centre[b] += v[static_cast<std::size_t>(2 * b)] * dt;
          Vec3i img = Vec3i::Zero();
          pk.box.wrap(pk.centre[b], dummy, img);
          const Vec3 omega = v[static_cast<std::size_t>(2 * b + 1)] / lever;
          const double angle = omega.norm() * dt;
          if (angle > 0)
            pk.q[b] = (Quat(Eigen::AngleAxisd(angle, omega / omega.norm())) * pk.q[b]).normalized();
          pk.place(b);
        }
        for (Index k = 0; k < nf; ++k) {
          const Index i = pk.free_index(k);
          pk.p.x[i] += v[static_cast<std::size_t>(2 * nr + k)] * dt;
          Vec3 dummy = Vec3::Zero();
          pk.box.wrap(pk.p.x[i], dummy, pk.p.image[i]);
        }
      },
      tol, budget);
  if (used >= 0) return used;
  std::ostringstream s;
  s << "rod packing did not relax at phi = " << phi_stage << " within the iteration budget ("
    << budget << "): the target is too close to jamming for this packer; use phi <= "
    << RodPackingParams::max_phi();
  throw InputError(s.str());
}

}  // namespace

void RodPackingParams::validate() const {
  require(std::isfinite(phi) && phi > 0 && phi <= max_phi(), "phi", phi,
          "in (0, " + std::to_string(max_phi()) + "] (the rod packer's reach)");
  shape.validate();
  require(n_spheres >= 0, "n_spheres", static_cast<double>(n_spheres), ">= 0");
  require_positive("sphere_radius", sphere_radius);
  require(std::isfinite(inflate) && inflate > 0 && inflate < 0.1, "inflate", inflate,
          "in (0, 0.1)");
  require(max_iterations > 0, "max_iterations", max_iterations, ">= 1");
}

Index rods_for_phi(const Box& box, const RodPackingParams& params) {
  params.validate();
  const double rest = params.phi * box.volume() -
                      static_cast<double>(params.n_spheres) * sphere_volume(params.sphere_radius);
  const auto n = static_cast<Index>(std::llround(rest / rod_volume(params.shape)));
  require(n >= 1, "phi * box volume - sphere volume", rest, "large enough to hold one rod");
  return n;
}

Box box_for_rods(Index n_rods, const RodPackingParams& params, const Vec3& aspect) {
  params.validate();
  require(n_rods >= 0 && n_rods + params.n_spheres >= 1, "n_rods", static_cast<double>(n_rods),
          ">= 0, with at least one body in all");
  for (int d = 0; d < 3; ++d) require_positive("box aspect", aspect[d]);
  const double volume = solid_volume(n_rods, params) / params.phi;
  const double unit = std::cbrt(volume / aspect.prod());
  return Box(unit * aspect.x(), unit * aspect.y(), unit * aspect.z());
}

RodPacking rod_packing(const Box& box, Index n_rods, const RodPackingParams& params) {
  params.validate();
  require(n_rods >= 0 && n_rods + params.n_spheres >= 1, "n_rods", static_cast<double>(n_rods),
          ">= 0, with at least one body in all");
  RodPacking out;
  out.box = box;
  out.shape = params.shape;
  out.sphere_radius = params.sphere_radius;
  out.phi = solid_volume(n_rods, params) / box.volume();
  require(out.phi <= RodPackingParams::max_phi(), "phi (from n_rods and box)", out.phi,
          "<= " + std::to_string(RodPackingParams::max_phi()));

  Packer pk{box, params.shape, n_rods, {}, {}, {}, params.shape.member_offsets(), 1.0, 1.0};
  for (const Vec3& d : pk.offsets) pk.arm = std::max(pk.arm, d.norm() + params.shape.radius);
  std::mt19937_64 rng(params.seed);
  std::uniform_real_distribution<double> ux(0, box.edges().x()), uy(0, box.edges().y()),
      uz(0, box.edges().z());
  pk.p.reserve(n_rods * params.shape.n_s + params.n_spheres);
  for (Index b = 0; b < n_rods; ++b) {
    pk.centre.emplace_back(ux(rng), uy(rng), uz(rng));
    pk.q.push_back(random_orientation(rng));
    for (int k = 0; k < params.shape.n_s; ++k) {
      const Index i = pk.p.add(pk.centre.back(), params.shape.radius, 1.0);
      pk.p.body[i] = static_cast<std::int32_t>(b);
    }
  }
  for (Index k = 0; k < params.n_spheres; ++k)
    pk.p.add(Vec3(ux(rng), uy(rng), uz(rng)), params.sphere_radius, 1.0);

  const double final_scale = 1 + params.inflate;
  std::vector<double> stages;
  for (double s = 0.30; s < out.phi - 1e-9; s += (s < 0.5 ? 0.04 : 0.02)) stages.push_back(s);
  const double rmin = std::min(params.shape.radius, params.sphere_radius);
  NeighbourList nl(0.3 * rmin, 0.0);
  int used = 0;
  for (double s : stages) {
    const double scale = std::cbrt(s / out.phi) * final_scale;
    used += relax(pk, nl, scale, 1e-2, params.max_iterations - used, s);
  }
  used += relax(pk, nl, final_scale, 0.5 * params.inflate / final_scale,
                params.max_iterations - used, out.phi);
  out.iterations = used;
  pk.scale = pk.offset_scale = 1.0;
  pk.place_all();
  out.centre = pk.centre;
  out.orientation = pk.q;
  for (Index k = 0; k < pk.n_free(); ++k) out.sphere_x.push_back(pk.p.x[pk.free_index(k)]);
  nl.build(pk.p, box);
  out.min_gap = std::numeric_limits<double>::infinity();
  for (Index i = 0; i < pk.p.size(); ++i)
    for (std::int64_t k = nl.offsets()[i]; k < nl.offsets()[i + 1]; ++k) {
      const Index j = nl.partners()[k];
      Vec3 d = pk.p.x[j] - pk.p.x[i];
      box.minimum_image(d);
      out.min_gap = std::min(out.min_gap, d.norm() - pk.p.radius[i] - pk.p.radius[j]);
    }
  return out;
}

void add_to_scene(const RodPacking& packing, Scene& scene, double rho) {
  for (std::size_t b = 0; b < packing.centre.size(); ++b)
    scene.bodies.add_rod(scene.particles, scene.box, packing.shape, packing.centre[b],
                         packing.orientation[b], rho);
  for (const Vec3& x : packing.sphere_x) scene.particles.add(x, packing.sphere_radius, rho);
}

}  // namespace densus
