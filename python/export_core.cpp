// Box, flows, particles (numpy views) and the scene.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/scene.hpp"
#include "numpy_views.hpp"

namespace py = pybind11;
using namespace densus;
using namespace densus::python;

namespace {

void assign_vec3(std::vector<Vec3>& dst,
                 const py::array_t<double, py::array::c_style | py::array::forcecast>& a,
                 const char* name) {
  if (a.ndim() != 2 || a.shape(1) != 3 || static_cast<std::size_t>(a.shape(0)) != dst.size())
    throw InputError(std::string(name) + " must have shape (" + std::to_string(dst.size()) +
                     ", 3)");
  auto r = a.unchecked<2>();
  for (std::size_t i = 0; i < dst.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      require_finite(name, r(static_cast<py::ssize_t>(i), d));
      dst[i][d] = r(static_cast<py::ssize_t>(i), d);
    }
}

}  // namespace

void export_core(py::module_& m) {
  py::class_<Box>(m, "Box", "Periodic box [0,Lx)x[0,Ly)x[0,Lz), Lees-Edwards in y for shear.")
      .def(py::init<double, double, double>(), py::arg("lx"), py::arg("ly"), py::arg("lz"))
      .def_property_readonly(
          "edges",
          [](const Box& b) {
            return std::vector<double>{b.edges().x(), b.edges().y(), b.edges().z()};
          })
      .def_property_readonly("volume", &Box::volume)
      .def_property_readonly("le_offset", &Box::le_offset)
      .def_property_readonly("le_velocity", &Box::le_velocity)
      .def("minimum_image", [](const Box& b, const std::vector<double>& d) {
        Vec3 v(d.at(0), d.at(1), d.at(2));
        const int ky = b.minimum_image(v);
        return py::make_tuple(std::vector<double>{v.x(), v.y(), v.z()}, ky);
      });

  py::class_<Flow, std::shared_ptr<Flow>>(m, "Flow", "Imposed streaming flow U_x(y) x^.")
      .def_property_readonly("name", &Flow::name)
      .def("ux", &Flow::ux, py::arg("y"))
      .def("dux_dy", &Flow::dux_dy, py::arg("y"))
      .def_property_readonly("max_shear_rate", &Flow::max_shear_rate);
  py::class_<SimpleShear, Flow, std::shared_ptr<SimpleShear>>(
      m, "SimpleShear", "U_x = shear_rate (y - Ly/2) with Lees-Edwards boundaries.")
      .def(py::init<double, double>(), py::arg("shear_rate"), py::arg("ly"))
      .def_property_readonly("shear_rate", &SimpleShear::shear_rate);
  py::class_<Sinusoidal, Flow, std::shared_ptr<Sinusoidal>>(
      m, "Sinusoidal", "U_x = kappa sin(2 pi y / Ly) in a fixed periodic box.")
      .def(py::init<double, double>(), py::arg("kappa"), py::arg("ly"))
      .def_property_readonly("kappa", &Sinusoidal::kappa);
  py::class_<TabulatedFlow, Flow, std::shared_ptr<TabulatedFlow>>(
      m, "TabulatedFlow",
      "Periodic U_x(y) from n >= 4 samples at y_k = k Ly / n (periodic cubic spline).")
      .def(py::init<std::vector<double>, double>(), py::arg("ux_samples"), py::arg("ly"))
      .def_property_readonly("samples", &TabulatedFlow::samples);

  py::class_<Particles>(m, "Particles",
                        "Sphere arrays. x, v, w, f, t, stress views are numpy arrays sharing "
                        "memory with the engine (valid until particles are added).")
      .def("add", &Particles::add, py::arg("position"), py::arg("radius"), py::arg("rho") = 1.0,
           py::arg("species") = 0)
      .def("__len__", &Particles::size)
      .def_property(
          "x", [](py::object s) { return vec3_view(s.cast<Particles&>().x, s); },
          [](Particles& p, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            assign_vec3(p.x, a, "x");
          })
      .def_property(
          "v", [](py::object s) { return vec3_view(s.cast<Particles&>().v, s); },
          [](Particles& p, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            assign_vec3(p.v, a, "v");
          })
      .def_property(
          "w", [](py::object s) { return vec3_view(s.cast<Particles&>().w, s); },
          [](Particles& p, py::array_t<double, py::array::c_style | py::array::forcecast> a) {
            assign_vec3(p.w, a, "w");
          })
      .def_property_readonly("f", [](py::object s) { return vec3_view(s.cast<Particles&>().f, s); })
      .def_property_readonly("t", [](py::object s) { return vec3_view(s.cast<Particles&>().t, s); })
      .def_property_readonly(
          "radius", [](py::object s) { return scalar_view(s.cast<Particles&>().radius, s); })
      .def_property_readonly("mass",
                             [](py::object s) { return scalar_view(s.cast<Particles&>().mass, s); })
      .def_property_readonly(
          "species", [](py::object s) { return scalar_view(s.cast<Particles&>().species, s); })
      .def_property_readonly(
          "id",
          [](const Particles& p) {  // a copy: ids are the engine's to keep
            return py::array_t<Index>(static_cast<py::ssize_t>(p.id.size()), p.id.data());
          },
          "Index of each particle when it was added; follows the particle when the scene sorts "
          "its particles (Scene.sort_every). Run files and checkpoints are in id order.")
      .def_property_readonly(
          "stress_contact",
          [](py::object s) { return mat3_view(s.cast<Particles&>().stress_contact, s); })
      .def_property_readonly(
          "stress_lubrication",
          [](py::object s) { return mat3_view(s.cast<Particles&>().stress_lubrication, s); })
      .def_property_readonly("stress", [](const Particles& p) {
        // Sum of the two parts: a new array, not a view.
        py::array_t<double> out(
            {static_cast<py::ssize_t>(p.size()), py::ssize_t{3}, py::ssize_t{3}});
        auto o = out.mutable_unchecked<3>();
        for (Index i = 0; i < p.size(); ++i)
          for (int a = 0; a < 3; ++a)
            for (int b = 0; b < 3; ++b)
              o(i, a, b) = p.stress_contact[i](a, b) + p.stress_lubrication[i](a, b);
        return out;
      });

  py::class_<TimeStepLimits>(m, "TimeStepLimits")
      .def_readonly("contact", &TimeStepLimits::contact)
      .def_readonly("lubrication", &TimeStepLimits::lubrication)
      .def_readonly("drag", &TimeStepLimits::drag)
      .def_property_readonly("chosen", &TimeStepLimits::chosen)
      .def_property_readonly("limiting", &TimeStepLimits::limiting)
      .def("__repr__", [](const TimeStepLimits& l) {
        return "TimeStepLimits(contact=" + std::to_string(l.contact) +
               ", lubrication=" + std::to_string(l.lubrication) +
               ", drag=" + std::to_string(l.drag) + ", limiting='" + l.limiting() + "')";
      });

  py::class_<Observables>(m, "Observables", "Bulk rheology of the last step (SPEC §5).")
      .def_property_readonly("stress",
                             [](const Observables& o) {
                               return py::array_t<double>({3, 3}, o.stress.data());
                             })
      .def_property_readonly("stress_contact",
                             [](const Observables& o) {
                               return py::array_t<double>({3, 3}, o.stress_contact.data());
                             })
      .def_property_readonly("stress_lubrication",
                             [](const Observables& o) {
                               return py::array_t<double>({3, 3}, o.stress_lubrication.data());
                             })
      .def_readonly("pressure", &Observables::pressure)
      .def_readonly("shear_stress", &Observables::shear_stress)
      .def_readonly("mu", &Observables::mu)
      .def_readonly("viscous_number", &Observables::viscous_number)
      .def_readonly("contact_number", &Observables::contact_number)
      .def_readonly("max_stokes", &Observables::max_stokes)
      .def_readonly("strain", &Observables::strain)
      .def_readonly("phi", &Observables::phi, "solid volume fraction (rods: union volume)")
      .def_readonly("box_height", &Observables::box_height, "Ly");

  py::class_<Trigger, std::shared_ptr<Trigger>>(
      m, "Trigger", "When an operation of the scene runs: a test of the step (HOOMD-blue's).")
      .def(
          "__call__", [](const Trigger& t, Index step) { return t(step); }, py::arg("step"));
  py::class_<PeriodicTrigger, Trigger, std::shared_ptr<PeriodicTrigger>>(
      m, "Periodic", "Fires at the steps with step % period == phase.")
      .def(py::init<Index, Index>(), py::arg("period") = 1, py::arg("phase") = 0)
      .def_property_readonly("period", &PeriodicTrigger::period)
      .def_property_readonly("phase", &PeriodicTrigger::phase);
  py::class_<OnTrigger, Trigger, std::shared_ptr<OnTrigger>>(m, "On", "Fires at one step.")
      .def(py::init<Index>(), py::arg("step"))
      .def_property_readonly("step", &OnTrigger::step);
  py::class_<OrTrigger, Trigger, std::shared_ptr<OrTrigger>>(m, "Or",
                                                             "Fires when any of its triggers does.")
      .def(py::init<std::vector<std::shared_ptr<Trigger>>>(), py::arg("triggers"))
      .def_property_readonly("triggers", &OrTrigger::triggers);
  py::class_<Integrator, std::shared_ptr<Integrator>>(
      m, "Integrator",
      "The scene's integrator: sub-steps before the observers (squeeze solve) and the advance.")
      .def_property_readonly("name", &Integrator::name);

  auto no_none = [](const std::vector<std::shared_ptr<Engine>>& e, const char* what) {
    for (const auto& x : e)
      if (!x) throw InputError(std::string(what) + " must not contain None");
  };
  py::class_<Scene>(m, "Scene",
                    "Particles + box + flow, and a step of fixed structure: `forces` (force "
                    "engines, in order), the integrator's pre-observe part (squeeze solve), the "
                    "`operations` whose trigger fires (writers, checks: add_operation), the "
                    "integrator's advance, `updaters` (PressureControl), then the `after_step` "
                    "operations whose trigger fires (checkpoints, progress: add_after_step).")
      .def(py::init<Box, std::shared_ptr<Flow>, double, double>(), py::arg("box"), py::arg("flow"),
           py::arg("eta") = 1.0, py::arg("rho") = 1.0)
      .def_property_readonly(
          "particles", [](Scene& s) -> Particles& { return s.particles; },
          py::return_value_policy::reference_internal)
      .def_property_readonly(
          "box", [](Scene& s) -> Box& { return s.box; },
          py::return_value_policy::reference_internal)
      .def_property_readonly("flow", &Scene::flow_ptr)
      .def_property(
          "forces", [](const Scene& s) { return s.forces; },
          [no_none](Scene& s, std::vector<std::shared_ptr<Engine>> e) {
            no_none(e, "forces");
            s.forces = std::move(e);
          },
          "The force engines, run first in each step in this order.")
      .def_property("integrator", &Scene::integrator, &Scene::set_integrator,
                    "The integrator (SplitIntegrator); None: forces are evaluated only.")
      .def_property(
          "updaters", [](const Scene& s) { return s.updaters; },
          [no_none](Scene& s, std::vector<std::shared_ptr<Engine>> e) {
            no_none(e, "updaters");
            s.updaters = std::move(e);
          },
          "Run after the advance: changes of the box (PressureControl).")
      .def_property_readonly(
          "operations",
          [](const Scene& s) {
            std::vector<std::pair<std::shared_ptr<Engine>, std::shared_ptr<Trigger>>> out;
            for (const auto& o : s.operations) out.emplace_back(o.engine, o.trigger);
            return out;
          },
          "(engine, trigger) of each operation, in order.")
      .def("add_operation", &Scene::add_operation, py::arg("engine"),
           py::arg("trigger") = std::make_shared<PeriodicTrigger>(), py::keep_alive<1, 2>(),
           "Adds an observer (H5MDWriter, SanityCheck) run when `trigger` fires (default: every "
           "step), after the step's forces are complete and before the state advances.")
      .def_property_readonly(
          "after_step",
          [](const Scene& s) {
            std::vector<std::pair<std::shared_ptr<Engine>, std::shared_ptr<Trigger>>> out;
            for (const auto& o : s.after_step) out.emplace_back(o.engine, o.trigger);
            return out;
          },
          "(engine, trigger) of each after-step operation, in order.")
      .def("add_after_step", &Scene::add_after_step, py::arg("engine"),
           py::arg("trigger") = std::make_shared<PeriodicTrigger>(), py::keep_alive<1, 2>(),
           "Adds an operation run when the step is complete (CheckpointWriter, a progress "
           "display); `trigger` tests the number of steps done (Scene.step after the step).")
      .def("remove_operation", &Scene::remove_operation, py::arg("engine"),
           "Removes the operations of `engine` (observers and after-step); False if it had "
           "none.")
      .def_property_readonly("engines", &Scene::engines,
                             "Every engine in the order of a step (read only).")
      .def_property("dt", &Scene::dt, &Scene::set_dt)
      .def_property_readonly("time", &Scene::time)
      .def_property_readonly("step", &Scene::step)
      .def_property_readonly("eta", &Scene::eta)
      .def_property_readonly("rho", &Scene::rho)
      .def("time_step_limits", &Scene::time_step_limits)
      .def("choose_time_step", &Scene::choose_time_step,
           "Sets dt to the smallest stability limit of the engines and returns the limits.")
      .def("run", &Scene::run, py::arg("steps"), py::call_guard<py::gil_scoped_release>(),
           "Runs `steps` steps (GIL released).")
      .def("observables", &Scene::observables)
      .def("solid_volume", &Scene::solid_volume)
      .def("set_box_height", &Scene::set_box_height, py::arg("ly"),
           py::arg("move_particles") = true,
           "Sets Ly; the particles follow affinely (rods rigidly), keeping their velocities "
           "relative to the streaming flow (simple shear only).")
      .def_property("sort_every", &Scene::sort_every, &Scene::set_sort_every,
                    "Sort the particles in spatial order (memory locality of the pair loop) at "
                    "every step that is a multiple of this; 0 = never (default). Indices then "
                    "change; Particles.id follows each particle.")
      .def("sort_particles", &Scene::sort_particles,
           "Sorts the particles in spatial order now (see sort_every).")
      .def("reorder", &Scene::reorder, py::arg("order"),
           "Reorders the particles: new index k holds the particle that was at order[k].");
}
