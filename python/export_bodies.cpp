// Rigid bodies (rods): shapes, the body arrays of a scene (numpy views), the rigid-body
// integrator and rod packings.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bodies/rigid_body_integrator.hpp"
#include "core/scene.hpp"
#include "numpy_views.hpp"
#include "setup/rod_packing.hpp"

namespace py = pybind11;
using namespace densus;
using namespace densus::python;

namespace {

// Quaternions as [B, 4] (w, x, y, z): a copy (Eigen stores x, y, z, w).
py::array_t<double> quaternions(const std::vector<Quat>& q) {
  py::array_t<double> a({static_cast<py::ssize_t>(q.size()), py::ssize_t{4}});
  auto r = a.mutable_unchecked<2>();
  for (std::size_t b = 0; b < q.size(); ++b) {
    const auto i = static_cast<py::ssize_t>(b);
    r(i, 0) = q[b].w();
    r(i, 1) = q[b].x();
    r(i, 2) = q[b].y();
    r(i, 3) = q[b].z();
  }
  return a;
}
Quat to_quat(const std::vector<double>& q) {
  if (q.size() != 4) throw InputError("orientation must be a quaternion [w, x, y, z]");
  return Quat(q[0], q[1], q[2], q[3]);
}
Vec3 to_vec3(const std::vector<double>& v, const char* name) {
  if (v.size() != 3) throw InputError(std::string(name) + " must have 3 components");
  return Vec3(v[0], v[1], v[2]);
}
RodShape make_shape(std::optional<double> aspect_ratio, std::optional<int> n_s,
                    std::optional<double> spacing, double radius) {
  if (aspect_ratio && (n_s || spacing))
    throw InputError("give aspect_ratio or (n_s, spacing), not both");
  if (aspect_ratio) return RodShape::preset(*aspect_ratio, radius);
  if (!n_s) throw InputError("give aspect_ratio (1.5, 2, 3, ...) or n_s (and spacing)");
  RodShape s{*n_s, radius, spacing.value_or(radius)};
  s.validate();
  return s;
}

}  // namespace

void export_bodies(py::module_& m) {
  py::class_<RodShape>(m, "RodShape",
                       "n_s spheres of radius a on a line, spacing s (SPEC §3.4); AR = "
                       "(2a + (n_s-1) s)/(2a).")
      .def(py::init([](std::optional<double> aspect_ratio, std::optional<int> n_s,
                       std::optional<double> spacing,
                       double radius) { return make_shape(aspect_ratio, n_s, spacing, radius); }),
           py::arg("aspect_ratio") = py::none(), py::arg("n_s") = py::none(),
           py::arg("spacing") = py::none(), py::arg("radius") = 1.0)
      .def_readonly("n_s", &RodShape::n_s)
      .def_readonly("radius", &RodShape::radius)
      .def_readonly("spacing", &RodShape::spacing)
      .def_property_readonly("length", &RodShape::length)
      .def_property_readonly("aspect_ratio", &RodShape::aspect_ratio)
      .def(
          "properties",
          [](const RodShape& s, double rho) {
            const RodProperties p = rod_properties(s, rho);
            py::dict d;
            d["volume"] = p.volume;
            d["mass"] = p.mass;
            d["inertia_axial"] = p.inertia_axial;
            d["inertia_transverse"] = p.inertia_transverse;
            return d;
          },
          py::arg("rho") = 1.0, "Exact union volume, mass and principal moments.");

  py::class_<RigidBodies>(m, "RigidBodies",
                          "Rods of a scene. x, v, angular_momentum, w, mass, ... are numpy "
                          "views (valid until bodies are added); orientation is a copy "
                          "[B, 4] (w, x, y, z). Half-step velocities between steps.")
      .def("__len__", &RigidBodies::size)
      .def_property_readonly("x",
                             [](py::object s) { return vec3_view(s.cast<RigidBodies&>().x, s); })
      .def_property_readonly("v",
                             [](py::object s) { return vec3_view(s.cast<RigidBodies&>().v, s); })
      .def_property_readonly("w",
                             [](py::object s) { return vec3_view(s.cast<RigidBodies&>().w, s); })
      .def_property_readonly("angular_momentum",
                             [](py::object s) { return vec3_view(s.cast<RigidBodies&>().L, s); })
      .def_property_readonly(
          "inertia", [](py::object s) { return vec3_view(s.cast<RigidBodies&>().inertia, s); })
      .def_property_readonly(
          "mass", [](py::object s) { return scalar_view(s.cast<RigidBodies&>().mass, s); })
      .def_property_readonly(
          "volume", [](py::object s) { return scalar_view(s.cast<RigidBodies&>().volume, s); })
      .def_property_readonly(
          "first", [](py::object s) { return scalar_view(s.cast<RigidBodies&>().first, s); })
      .def_property_readonly(
          "count", [](py::object s) { return scalar_view(s.cast<RigidBodies&>().count, s); })
      .def_property_readonly("orientation", [](const RigidBodies& b) { return quaternions(b.q); })
      .def_property_readonly(
          "axis",
          [](const RigidBodies& b) {
            py::array_t<double> a({static_cast<py::ssize_t>(b.size()), py::ssize_t{3}});
            auto r = a.mutable_unchecked<2>();
            for (Index k = 0; k < b.size(); ++k) {
              const Vec3 p = b.q[k] * Vec3::UnitX();
              for (int d = 0; d < 3; ++d) r(k, d) = p[d];
            }
            return a;
          },
          "Rod axes q e_x, [B, 3] (a copy).");

  py::reinterpret_borrow<py::class_<Particles>>(m.attr("Particles"))
      .def_property_readonly(
          "body", [](py::object s) { return scalar_view(s.cast<Particles&>().body, s); },
          "Body index of each sphere (-1: free sphere), a numpy view.");

  auto scene = py::reinterpret_borrow<py::class_<Scene>>(m.attr("Scene"));
  scene
      .def_property_readonly(
          "bodies", [](Scene& s) -> RigidBodies& { return s.bodies; },
          py::return_value_policy::reference_internal)
      .def(
          "add_rod",
          [](Scene& s, const std::vector<double>& centre, const std::vector<double>& orientation,
             const RodShape& shape, double rho, const std::vector<double>& velocity,
             const std::vector<double>& angular_velocity) {
            const Index b = s.bodies.add_rod(s.particles, s.box, shape, to_vec3(centre, "centre"),
                                             to_quat(orientation), rho);
            s.bodies.set_velocity(b, to_vec3(velocity, "velocity"),
                                  to_vec3(angular_velocity, "angular_velocity"));
            s.bodies.place_members(s.particles, s.box, b);
            return b;
          },
          py::arg("centre"), py::arg("orientation"), py::arg("shape"), py::arg("rho") = 1.0,
          py::arg("velocity") = std::vector<double>{0, 0, 0},
          py::arg("angular_velocity") = std::vector<double>{0, 0, 0},
          "Adds a rod (members appended to particles); orientation [w, x, y, z] maps e_x to "
          "the rod axis. Returns the body index.")
      .def(
          "set_body_velocities",
          [](Scene& s, py::array_t<double, py::array::c_style | py::array::forcecast> v,
             py::array_t<double, py::array::c_style | py::array::forcecast> w) {
            const auto nb = static_cast<py::ssize_t>(s.bodies.size());
            if (v.ndim() != 2 || v.shape(0) != nb || v.shape(1) != 3 || w.ndim() != 2 ||
                w.shape(0) != nb || w.shape(1) != 3)
              throw InputError("velocities must have shape (n_bodies, 3)");
            auto rv = v.unchecked<2>();
            auto rw = w.unchecked<2>();
            for (py::ssize_t b = 0; b < nb; ++b)
              s.bodies.set_velocity(b, Vec3(rv(b, 0), rv(b, 1), rv(b, 2)),
                                    Vec3(rw(b, 0), rw(b, 1), rw(b, 2)));
            s.bodies.place_all_members(s.particles, s.box);
          },
          py::arg("v"), py::arg("w"),
          "Sets every body's centre-of-mass velocity and angular velocity (members follow).");

  py::class_<RigidBodyIntegrator, Engine, std::shared_ptr<RigidBodyIntegrator>>(
      m, "RigidBodyIntegrator",
      "Leapfrog + quaternion rotation of rigid bodies from their members' forces and torques: "
      "the sub-step of SplitIntegrator after VelocityVerlet, in scenes with bodies.")
      .def(py::init<>());

  py::class_<RodPacking>(m, "RodPacking")
      .def_readonly("box", &RodPacking::box)
      .def_readonly("shape", &RodPacking::shape)
      .def_property_readonly("centre",
                             [](const RodPacking& p) {
                               std::vector<std::vector<double>> out;
                               for (const Vec3& c : p.centre) out.push_back({c.x(), c.y(), c.z()});
                               return out;
                             })
      .def_property_readonly("orientation",
                             [](const RodPacking& p) { return quaternions(p.orientation); })
      .def_property_readonly("sphere_x",
                             [](const RodPacking& p) {
                               std::vector<std::vector<double>> out;
                               for (const Vec3& c : p.sphere_x)
                                 out.push_back({c.x(), c.y(), c.z()});
                               return out;
                             })
      .def_readonly("sphere_radius", &RodPacking::sphere_radius)
      .def_readonly("phi", &RodPacking::phi)
      .def_readonly("min_gap", &RodPacking::min_gap)
      .def_readonly("iterations", &RodPacking::iterations)
      .def(
          "add_to_scene",
          [](const RodPacking& p, Scene& s, double rho) { add_to_scene(p, s, rho); },
          py::arg("scene"), py::arg("rho") = 1.0,
          "Adds the rods (then the free spheres) to the scene, at rest.");

  m.attr("MAX_ROD_PACKING_PHI") = RodPackingParams::max_phi();
  m.def(
      "rod_packing",
      [](double phi, std::optional<Index> n_rods, std::optional<std::vector<double>> box,
         std::optional<double> aspect_ratio, std::optional<int> n_s, std::optional<double> spacing,
         std::vector<double> aspect, std::uint64_t seed, Index n_spheres, double sphere_radius) {
        RodPackingParams p;
        p.phi = phi;
        p.seed = seed;
        p.n_spheres = n_spheres;
        p.sphere_radius = sphere_radius;
        p.shape =
            make_shape(aspect_ratio ? aspect_ratio : (n_s ? std::nullopt : std::optional(2.0)), n_s,
                       spacing, 1.0);
        p.validate();
        if (n_rods && box) throw InputError("give either n_rods or box, not both");
        Box b;
        Index count = 0;
        if (box) {
          if (box->size() != 3) throw InputError("box must be [Lx, Ly, Lz]");
          b = Box((*box)[0], (*box)[1], (*box)[2]);
          count = rods_for_phi(b, p);
        } else {
          if (!n_rods) throw InputError("give n_rods (number of rods) or box");
          if (aspect.size() != 3) throw InputError("aspect must be [ax, ay, az]");
          count = *n_rods;
          b = box_for_rods(count, p, Vec3(aspect[0], aspect[1], aspect[2]));
        }
        py::gil_scoped_release release;
        return rod_packing(b, count, p);
      },
      py::arg("phi"), py::arg("n_rods") = py::none(), py::arg("box") = py::none(),
      py::arg("aspect_ratio") = py::none(), py::arg("n_s") = py::none(),
      py::arg("spacing") = py::none(), py::arg("aspect") = std::vector<double>{1, 1, 1},
      py::arg("seed") = 1, py::arg("n_spheres") = 0, py::arg("sphere_radius") = 1.0,
      "Random overlap-free isotropic packing of rods (aspect_ratio 1.5, 2, 3, ... or n_s and "
      "spacing; default AR 2), optionally mixed with n_spheres free spheres, at union-volume "
      "fraction phi (<= MAX_ROD_PACKING_PHI), with n_rods rods or as many as fill `box`.");
}
