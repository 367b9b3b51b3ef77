// Engines and their parameter structs. Parameters are declared once, in the C++ structs;
// here they only get names and doc lines.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "core/errors.hpp"
#include "core/scene.hpp"
#include "forces/drag_engine.hpp"
#include "forces/pair_forces.hpp"
#include "integrate/lubrication_splitting.hpp"
#include "integrate/pressure_control.hpp"
#include "integrate/split_integrator.hpp"
#include "integrate/velocity_verlet.hpp"

namespace py = pybind11;
using namespace densus;

namespace {
// Lets Python classes be engines. The scene runs with the GIL released (Scene.run), so the
// calls into Python take it; the scene goes to Python by reference (a copy would be another
// scene).
class PyEngine : public Engine {
 public:
  explicit PyEngine(Stage stage) : stage_(stage) {}
  // The Python class's name.
  std::string name() const override {
    py::gil_scoped_acquire gil;
    return py::str(py::type::of(py::cast(this)).attr("__name__"));
  }
  Stage stage() const override { return stage_; }
  void apply(Scene& scene) override {
    py::gil_scoped_acquire gil;
    const py::function f = py::get_override(this, "apply");
    if (!f) throw InputError("a Python engine must define apply(self, scene)");
    f(py::cast(&scene, py::return_value_policy::reference));
  }

 private:
  Stage stage_;
};
}  // namespace

void export_engines(py::module_& m) {
  py::enum_<Stage>(m, "Stage",
                   "What part of a step an engine is, in order: force, force_split (the "
                   "integrator's sub-steps that need every force first), observe (reads the "
                   "step's forces: SanityCheck, H5MDWriter), integrate, box (changes of the box "
                   "that follow the step's stress: PressureControl). A description: the "
                   "scene's structure sets the order.")
      .value("force", Stage::force)
      .value("force_split", Stage::force_split)
      .value("observe", Stage::observe)
      .value("integrate", Stage::integrate)
      .value("box", Stage::box)
      .value("after_step", Stage::after_step);
  py::class_<Engine, PyEngine, std::shared_ptr<Engine>>(
      m, "Engine",
      "One operation of a step. Subclass it in Python (define apply(self, scene); call "
      "Engine.__init__(self, stage)) for an operation in Python: a progress display, a "
      "monitor; its name is its class's. The scene takes the GIL to call it, so Python "
      "operations belong on sparse triggers.")
      .def(py::init<Stage>(), py::arg("stage") = Stage::after_step)
      .def_property_readonly("name", &Engine::name)
      .def_property_readonly("stage", &Engine::stage)
      .def("apply", &Engine::apply, py::arg("scene"));

  py::class_<LubricationParams>(m, "Lubrication",
                                "Regularised lubrication (SPEC §3.2): squeeze 6 pi eta "
                                "(a_i a_j/(a_i+a_j))^2 v_n / max(h, h_c a') and the log shear "
                                "term, zero beyond h_out a'.")
      .def(py::init([](double eta, double h_c, double h_out, bool log_term, bool ambient_strain) {
             LubricationParams p{eta, h_c, h_out, log_term, ambient_strain};
             p.validate();
             return p;
           }),
           py::arg("eta") = 1.0, py::arg("h_c") = 1e-3, py::arg("h_out") = 0.5,
           py::arg("log_term") = true, py::arg("ambient_strain") = false,
           "ambient_strain: squeeze on v_n - h n.E.n (LAMMPS lubricate/poly's form, SPEC §3.2 "
           "variant); off: the paper's v_n.")
      .def_readonly("eta", &LubricationParams::eta)
      .def_readonly("h_c", &LubricationParams::h_c)
      .def_readonly("h_out", &LubricationParams::h_out)
      .def_readonly("log_term", &LubricationParams::log_term)
      .def_readonly("ambient_strain", &LubricationParams::ambient_strain);

  py::class_<ContactParams>(m, "HookeanContact",
                            "Hookean contact (SPEC §3.3): -k_n delta n + k_t xi, Coulomb cap "
                            "|k_t xi| <= mu_p k_n delta; mu_p = 0 is frictionless.")
      .def(py::init([](double k_n, double k_t, double mu_p) {
             ContactParams p{k_n, k_t, mu_p};
             p.validate();
             return p;
           }),
           py::arg("k_n") = ContactParams{}.k_n, py::arg("k_t") = ContactParams{}.k_t,
           py::arg("mu_p") = ContactParams{}.mu_p)
      .def_readonly("k_n", &ContactParams::k_n)
      .def_readonly("k_t", &ContactParams::k_t)
      .def_readonly("mu_p", &ContactParams::mu_p);

  py::class_<PairForces, Engine, std::shared_ptr<PairForces>>(
      m, "PairForces",
      "Generic pair loop: neighbour list (cell + Verlet, skin), contact history, stress.")
      .def(py::init<std::optional<LubricationParams>, std::optional<ContactParams>, double>(),
           py::arg("lubrication") = py::none(), py::arg("contact") = py::none(),
           py::arg("skin") = 0.3)
      .def_property_readonly("lubrication", &PairForces::lubrication)
      .def_property_readonly("contact", &PairForces::contact)
      .def_property_readonly("neighbour_builds",
                             [](const PairForces& p) { return p.neighbours().builds(); })
      .def_property_readonly("neighbour_pairs",
                             [](const PairForces& p) { return p.neighbours().pair_count(); })
      .def_property_readonly("squeeze_split", &PairForces::squeeze_split)
      .def_property(
          "fast_path", &PairForces::fast_path, &PairForces::set_fast_path,
          "Vectorised loop over active pairs for the steps it handles (explicit and split "
          "squeeze) "
          "(default True); False = the generic loop always (same results to rounding)")
      .def_property_readonly(
          "active_pair_builds", [](const PairForces& p) { return p.batch().active().builds(); },
          "Rebuilds of the vectorised loop's active-pair list (pairs within reach + margin)");

  py::class_<LubricationSplitting, Engine, std::shared_ptr<LubricationSplitting>>(
      m, "LubricationSplitting",
      "Stable squeeze lubrication (SPEC §4): the PairForces engine leaves its squeeze term to "
      "this engine, which integrates it pair by pair: scheme 'implicit' (backward Euler, "
      "symmetric Gauss-Seidel over the pairs, warm-started, passes until the largest impulse "
      "change "
      "is below `tolerance` times the largest impulse) or 'shardlow' (exact pairwise "
      "relaxation, forward + backward sweep). Give it to SplitIntegrator (the scene's "
      "integrator runs it after every force engine); the time step is then set by the "
      "contacts and the drag.")
      .def(py::init([](std::shared_ptr<PairForces> pairs, const std::string& scheme,
                       double tolerance, int max_sweeps) {
             return std::make_shared<LubricationSplitting>(
                 std::move(pairs), LubricationSplitting::scheme_from_name(scheme), tolerance,
                 max_sweeps);
           }),
           py::arg("pairs"), py::arg("scheme") = "implicit", py::arg("tolerance") = 1e-3,
           py::arg("max_sweeps") = 100)
      .def_property_readonly("scheme",
                             [](const LubricationSplitting& e) {
                               return LubricationSplitting::scheme_name(e.scheme());
                             })
      .def_property_readonly("tolerance", &LubricationSplitting::tolerance)
      .def_property_readonly("max_sweeps", &LubricationSplitting::max_sweeps)
      .def_property_readonly("last_sweeps", &LubricationSplitting::last_sweeps,
                             "Gauss-Seidel passes of the last step")
      .def_property_readonly("mean_sweeps", &LubricationSplitting::mean_sweeps,
                             "Gauss-Seidel passes per step so far")
      .def("residual", &LubricationSplitting::residual, py::arg("scene"),
           "Relative residual of the backward-Euler squeeze system after the last step.");

  py::class_<PressureControl, Engine, std::shared_ptr<PressureControl>>(
      m, "PressureControl",
      "Pressure-imposed simple shear (docs/pressure_control.md): after each step the box "
      "height follows d ln Ly = dt/(K tau) clamp((m - target)/target, -1, max_error), m the "
      "step's -sigma_yy (measure 'normal_stress') or P (measure 'pressure'); the particles "
      "follow affinely. An updater of the scene (scene.updaters).")
      .def(py::init([](double target, double relaxation_time, double stiffness,
                       const std::string& measure, double max_error) {
             if (measure != "normal_stress" && measure != "pressure")
               throw InputError("measure = '" + measure +
                                "' is invalid: must be 'normal_stress' or 'pressure'");
             return std::make_shared<PressureControl>(target, relaxation_time, stiffness,
                                                      measure == "pressure"
                                                          ? PressureControl::Measure::pressure
                                                          : PressureControl::Measure::normal_stress,
                                                      max_error);
           }),
           py::arg("target"), py::arg("relaxation_time"), py::arg("stiffness"),
           py::arg("measure") = "normal_stress", py::arg("max_error") = 10.0)
      .def_property_readonly("target", &PressureControl::target)
      .def_property_readonly("relaxation_time", &PressureControl::relaxation_time)
      .def_property_readonly("stiffness", &PressureControl::stiffness)
      .def_property_readonly(
          "measure",
          [](const PressureControl& e) {
            return e.measure() == PressureControl::Measure::pressure ? "pressure" : "normal_stress";
          })
      .def_property_readonly("max_error", &PressureControl::max_error)
      .def("measured", &PressureControl::measured, py::arg("scene"),
           "The controlled stress of the scene's last step.")
      .def_static("stiffness_at", &PressureControl::stiffness_at, py::arg("viscous_number"),
                  "K(J) = 2 (1 + sqrt J)/sqrt J, the stiffness of phi = phi_J/(1 + sqrt J).");

  py::class_<StokesDrag, Engine, std::shared_ptr<StokesDrag>>(
      m, "StokesDrag", "F = 6 pi eta a (U - u), T = 8 pi eta a^3 (Omega - w).")
      .def(py::init<>());
  py::class_<VelocityVerlet, Engine, std::shared_ptr<VelocityVerlet>>(
      m, "VelocityVerlet",
      "Velocity Verlet (kick-drift form) with rotation: the advance of SplitIntegrator.")
      .def(py::init<>());
  py::class_<SplitIntegrator, Integrator, std::shared_ptr<SplitIntegrator>>(
      m, "SplitIntegrator",
      "The scenes' integrator: velocity Verlet for the particles, the rigid-body update when "
      "the scene has bodies, and with `squeeze` (a LubricationSplitting) the squeeze term "
      "split off and solved before the observers; squeeze=None: explicit.")
      .def(py::init<std::shared_ptr<LubricationSplitting>>(), py::arg("squeeze") = py::none())
      .def_property_readonly("squeeze", &SplitIntegrator::squeeze);
}
