// Walls (docs/walls.md): the wall-bounded flows, wall particles and the wall observables.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/scene.hpp"
#include "core/tabulated_wall_flow.hpp"
#include "core/walls.hpp"
#include "setup/rod_packing.hpp"

namespace py = pybind11;
using namespace densus;

namespace {
std::vector<double> list3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

void export_walls(py::module_& m) {
  py::class_<WallBoundedFlow, Flow, std::shared_ptr<WallBoundedFlow>>(
      m, "WallBoundedFlow",
      "A flow between walls: bottom wall y < y_bottom, top wall y > y_top (periodic box).")
      .def_property_readonly("y_bottom", &WallBoundedFlow::y_bottom)
      .def_property_readonly("y_top", &WallBoundedFlow::y_top)
      .def_property_readonly("gap", &WallBoundedFlow::gap)
      .def("wall_velocity", &WallBoundedFlow::wall_velocity, py::arg("wall"),
           "x-velocity of wall 1 (bottom) or 2 (top).");
  py::class_<CouetteFlow, WallBoundedFlow, std::shared_ptr<CouetteFlow>>(
      m, "CouetteFlow", "Plane Couette: walls at -V and +V, U_x linear between them.")
      .def(py::init<double, double, double>(), py::arg("wall_speed"), py::arg("y_bottom"),
           py::arg("y_top"))
      .def_property_readonly("wall_speed", &CouetteFlow::wall_speed);
  py::class_<ChannelFlow, WallBoundedFlow, std::shared_ptr<ChannelFlow>>(
      m, "ChannelFlow", "Plane Poiseuille: walls at rest, U_x = 4 U_max s (1 - s).")
      .def(py::init<double, double, double>(), py::arg("u_max"), py::arg("y_bottom"),
           py::arg("y_top"))
      .def_property_readonly("u_max", &ChannelFlow::u_max);
  py::class_<TabulatedWallFlow, WallBoundedFlow, std::shared_ptr<TabulatedWallFlow>>(
      m, "TabulatedWallFlow",
      "U_x across the gap from n >= 3 samples at y_k = y_bottom + k gap / (n - 1) (the ends: "
      "the walls' velocities), natural cubic spline.")
      .def(py::init<std::vector<double>, double, double>(), py::arg("ux_samples"),
           py::arg("y_bottom"), py::arg("y_top"))
      .def_property_readonly("samples", &TabulatedWallFlow::samples);

  auto particles = py::reinterpret_borrow<py::class_<Particles>>(m.attr("Particles"));
  particles
      .def(
          "make_wall",
          [](Particles& p, Index i, int wall, const std::vector<double>& velocity) {
            if (velocity.size() != 3) throw InputError("wall velocity must have 3 components");
            p.make_wall(i, wall, Vec3(velocity[0], velocity[1], velocity[2]));
          },
          py::arg("i"), py::arg("wall"), py::arg("velocity"),
          "Makes particle i a particle of wall 1 (bottom) or 2 (top) moving at velocity.")
      .def_property_readonly(
          "wall",
          [](const Particles& p) {  // a copy: membership changes through make_wall only
            return py::array_t<std::int32_t>(static_cast<py::ssize_t>(p.wall.size()),
                                             p.wall.data());
          },
          "Wall of each particle: 0 suspension, 1 bottom wall, 2 top wall.")
      .def_property_readonly("has_walls", &Particles::has_walls);

  py::class_<WallCounts>(m, "WallCounts")
      .def_readonly("bottom", &WallCounts::bottom)
      .def_readonly("top", &WallCounts::top);
  m.def("freeze_walls", &freeze_walls, py::arg("scene"),
        "Spheres outside the flow's gap become wall particles at the walls' velocities.");

  m.def(
      "moved_rod_packing",
      [](RodPacking p, double dy, const Box& box) {
        require_finite("dy", dy);
        for (Vec3& c : p.centre) c.y() += dy;
        p.box = box;
        return p;
      },
      py::arg("packing"), py::arg("dy"), py::arg("box"),
      "A copy of the rod packing with its centres moved up by dy, in `box` (rods packed in the "
      "gap of a wall-bounded box).");

  auto obs = py::reinterpret_borrow<py::class_<Observables>>(m.attr("Observables"));
  obs.def_property_readonly(
         "wall_force_bottom", [](const Observables& o) { return list3(o.wall_force_bottom); },
         "force on the bottom wall (walls only)")
      .def_property_readonly(
          "wall_force_top", [](const Observables& o) { return list3(o.wall_force_top); },
          "force on the top wall (walls only)")
      .def_property_readonly(
          "drag_force", [](const Observables& o) { return list3(o.drag_force); },
          "total drag on the suspension (walls only)")
      .def_readonly("wall_area", &Observables::wall_area, "Lx Lz (walls only)");
}
