// densus.kernels.wall_lubrication: the sphere-plane lubrication kernel
// (engine/forces/wall_lubrication.hpp) over numpy arrays, for engines outside a densus Scene
// whose walls are planes of the host code (YADE's Wall, Facet and Box bodies, yade-pkg/).
// Only loops over arrays and calls the kernel.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "core/errors.hpp"
#include "forces/wall_lubrication.hpp"

namespace py = pybind11;
using namespace densus;

namespace {

using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

std::vector<Vec3> rows(const CArray& a, py::ssize_t n, const char* name) {
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3)
    throw InputError(std::string(name) + " must have shape (" + std::to_string(n) + ", 3)");
  std::vector<Vec3> out(static_cast<std::size_t>(n));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    for (int d = 0; d < 3; ++d) require_finite(name, r(i, d));
    out[static_cast<std::size_t>(i)] = Vec3(r(i, 0), r(i, 1), r(i, 2));
  }
  return out;
}

py::array_t<double> to_array(const std::vector<Vec3>& v) {
  py::array_t<double> a({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int d = 0; d < 3; ++d) r(static_cast<py::ssize_t>(i), d) = v[i][d];
  return a;
}

struct Planes {
  std::vector<Vec3> point, normal, velocity, spin, centre;
};

Planes read_planes(const CArray& point, const CArray& normal, const CArray& velocity,
                   const CArray& spin, const CArray& centre) {
  if (point.ndim() != 2) throw InputError("plane point must have shape (P, 3)");
  const auto n = point.shape(0);
  Planes p{rows(point, n, "plane point"), rows(normal, n, "plane normal"),
           rows(velocity, n, "plane velocity"), rows(spin, n, "plane spin"),
           rows(centre, n, "plane centre")};
  for (std::size_t k = 0; k < p.normal.size(); ++k) {
    const double len = p.normal[k].norm();
    if (!(std::abs(len - 1) < 1e-9))
      throw InputError("plane normal[" + std::to_string(k) + "] has length " + std::to_string(len) +
                       ": must be a unit vector");
  }
  return p;
}

struct WallResult {
  std::vector<Vec3> f, t, plane_f, plane_t;
  py::ssize_t pairs = 0;  // sphere-plane pairs within h_out
};

// One sphere against one plane: the plane's surface velocity at the contact point is that of
// its body, translating with `velocity` and turning with `spin` about `centre`.
void add_wall_pair(const LubricationParams& lp, const Vec3& x, const Vec3& v, const Vec3& w,
                   double a, const Planes& pl, std::size_t i, std::size_t k, WallResult& r) {
  PlaneGeometry g = plane_shape(x, a, pl.point[k], pl.normal[k]);
  if (!in_wall_lubrication_range(lp, g)) return;
  const Vec3 c = x + (a + g.h) * g.n;  // foot of the perpendicular: where the plane is met
  add_plane_velocity(g, pl.velocity[k] + pl.spin[k].cross(c - pl.centre[k]), v, w);
  WallForce out;
  if (!wall_lubrication_force(lp, g, out)) return;
  ++r.pairs;
  r.f[i] += out.f;
  r.t[i] += out.torque;
  r.plane_f[k] -= out.f;
  r.plane_t[k] += (c - pl.centre[k]).cross(-out.f);
}

py::dict wall_lubrication(const CArray& x, const CArray& v, const CArray& w, const CArray& radius,
                          const CArray& point, const CArray& normal, const CArray& velocity,
                          const CArray& spin, const CArray& centre, std::optional<IArray> pairs,
                          double eta, double h_c, double h_out, bool log_term) {
  LubricationParams lp;
  lp.eta = eta;
  lp.h_c = h_c;
  lp.h_out = h_out;
  lp.log_term = log_term;
  lp.validate();
  if (radius.ndim() != 1) throw InputError("radius must be a 1-d array");
  const auto n = radius.shape(0);
  std::vector<double> a(static_cast<std::size_t>(n));
  for (py::ssize_t i = 0; i < n; ++i) {
    a[static_cast<std::size_t>(i)] = radius.at(i);
    require_positive("radius", a[static_cast<std::size_t>(i)]);
  }
  const auto X = rows(x, n, "positions"), V = rows(v, n, "velocities"),
             W = rows(w, n, "angular velocities");
  const Planes pl = read_planes(point, normal, velocity, spin, centre);
  const auto np = static_cast<py::ssize_t>(pl.point.size());
  std::vector<std::int64_t> list;  // (sphere, plane) pairs, flattened
  if (pairs) {
    if (pairs->ndim() != 2 || pairs->shape(1) != 2)
      throw InputError("pairs must have shape (M, 2): (sphere, plane) rows");
    auto pr = pairs->unchecked<2>();
    for (py::ssize_t m = 0; m < pairs->shape(0); ++m) {
      const auto i = pr(m, 0), k = pr(m, 1);
      if (i < 0 || i >= n || k < 0 || k >= np)
        throw InputError("pairs[" + std::to_string(m) + "] = (" + std::to_string(i) + ", " +
                         std::to_string(k) + ") is invalid: sphere in [0, " + std::to_string(n) +
                         "), plane in [0, " + std::to_string(np) + ")");
      list.push_back(i);
      list.push_back(k);
    }
  }
  WallResult r;
  r.f.assign(a.size(), Vec3::Zero());
  r.t.assign(a.size(), Vec3::Zero());
  r.plane_f.assign(pl.point.size(), Vec3::Zero());
  r.plane_t.assign(pl.point.size(), Vec3::Zero());
  {
    py::gil_scoped_release release;
    auto one = [&](std::size_t i, std::size_t k) {
      add_wall_pair(lp, X[i], V[i], W[i], a[i], pl, i, k, r);
    };
    if (pairs) {
      for (std::size_t m = 0; m < list.size(); m += 2)
        one(static_cast<std::size_t>(list[m]), static_cast<std::size_t>(list[m + 1]));
    } else {
      for (std::size_t i = 0; i < a.size(); ++i)
        for (std::size_t k = 0; k < pl.point.size(); ++k) one(i, k);
    }
  }
  py::dict out;
  out["force"] = to_array(r.f);
  out["torque"] = to_array(r.t);
  out["plane_force"] = to_array(r.plane_f);
  out["plane_torque"] = to_array(r.plane_t);
  out["pairs"] = r.pairs;
  return out;
}

}  // namespace

void export_wall_lubrication(py::module_& kernels) {
  kernels.def(
      "wall_lubrication", &wall_lubrication, py::arg("x"), py::arg("v"), py::arg("w"),
      py::arg("radius"), py::arg("point"), py::arg("normal"), py::arg("velocity"), py::arg("spin"),
      py::arg("centre"), py::arg("pairs") = py::none(), py::arg("eta") = 1.0, py::arg("h_c") = 1e-3,
      py::arg("h_out") = 0.5, py::arg("log_term") = true,
      "Sphere-plane lubrication (SPEC §3.2 with one radius infinite: squeeze 6 pi eta a^2 v_n "
      "/ max(h, h_c a), log shear 6 pi eta a (8/15) ln(a/h_eff), none beyond h_out a) of "
      "spheres (x, v, w, radius: (N, 3), (N,)) against planes (point, unit normal, and the "
      "plane's body: velocity, spin, centre: (P, 3)), over `pairs` (M, 2) of (sphere, plane) "
      "or every sphere against every plane. Returns a dict: force, torque (N, 3) on the "
      "spheres, plane_force, plane_torque (P, 3) on the planes' bodies (torque about centre), "
      "pairs (count within h_out).");
  kernels.def(
      "wall_lubrication_time_step",
      [](double a, double rho, double eta, double h_c, double h_out, bool log_term) {
        LubricationParams lp;
        lp.eta = eta;
        lp.h_c = h_c;
        lp.h_out = h_out;
        lp.log_term = log_term;
        lp.validate();
        require_positive("radius", a);
        require_positive("rho", rho);
        return wall_lubrication_time_step(lp, a, rho);
      },
      py::arg("radius"), py::arg("rho"), py::arg("eta") = 1.0, py::arg("h_c") = 1e-3,
      py::arg("h_out") = 0.5, py::arg("log_term") = true,
      "Stability limit of the explicit sphere-plane terms for a sphere of this radius and "
      "density: c_lubrication m / zeta(h_c a) (half a pair's), and the log term's.");
}
