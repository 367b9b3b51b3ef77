// File output, checkpoints and initial packings.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>

#include "core/errors.hpp"
#include "core/sanity_check.hpp"
#include "core/scene.hpp"
#include "forces/pair_forces.hpp"
#include "io/checkpoint.hpp"
#include "io/checkpoint_writer.hpp"
#include "io/h5md_writer.hpp"
#include "io/profile_sampler.hpp"
#include "setup/compression.hpp"
#include "setup/packing.hpp"

namespace py = pybind11;
using namespace densus;

namespace {
RunParameters to_parameters(const py::dict& d) {
  RunParameters p;
  for (auto [k, v] : d) {
    const auto key = py::str(k).cast<std::string>();
    if (py::isinstance<py::bool_>(v)) {
      p.set(key, static_cast<std::int64_t>(v.cast<bool>()));
    } else if (py::isinstance<py::int_>(v)) {
      p.set(key, v.cast<std::int64_t>());
    } else if (py::isinstance<py::float_>(v)) {
      p.set(key, v.cast<double>());
    } else {
      p.set(key, py::str(v).cast<std::string>());
    }
  }
  return p;
}
}  // namespace

void export_io(py::module_& m) {
  py::class_<H5MDWriter, Engine, std::shared_ptr<H5MDWriter>>(
      m, "H5MDWriter",
      "Writes the run as H5MD (docs/FILE_FORMAT.md). An operation of the scene: "
      "scene.add_operation(writer, writer.trigger). resume=True reopens the file and drops samples "
      "at or after the "
      "scene's current step. compress=True: lossless shuffle + deflate of the per-particle "
      "series. live=True (densus.scenes.run): SWMR mode, h5py.File(name, 'r', swmr=True) "
      "reads it while the run goes on; close() it at the end. last_step: also sample at this "
      "step (the run's last), whatever the intervals. precision='float32': the per-particle "
      "series in single precision. profile_every > 0: lays out /observables/profile_sums "
      "(bins of profile_bin_width, du window profile_delta) for a ProfileSampler(writer). "
      "host_walls=True: the walls are bodies of the host code (YADE), not particles: the file "
      "lays out the wall observables and the host appends them (append_host_walls).")
      .def(py::init([](const Scene& scene, const std::string& filename, Index snapshot_every,
                       Index observable_every, const py::dict& parameters, bool resume,
                       bool compress, bool live, Index last_step, const std::string& precision,
                       Index profile_every, double profile_bin_width, double profile_delta,
                       bool host_walls) {
             H5MDWriter::Options opt;
             opt.host_walls = host_walls;
             opt.compress = compress;
             opt.live = live;
             opt.last_step = last_step;
             if (precision != "float32" && precision != "float64")
               throw InputError("precision = '" + precision +
                                "' is invalid: must be float32 or float64");
             opt.single_precision = precision == "float32";
             require(profile_every >= 0, "profile_every", static_cast<double>(profile_every),
                     ">= 0 steps (0: no in-run sums)");
             opt.profile = {profile_every, profile_bin_width, profile_delta};
             return std::make_shared<H5MDWriter>(
                 scene, filename, snapshot_every, observable_every, to_parameters(parameters),
                 resume ? H5MDWriter::Mode::resume : H5MDWriter::Mode::create, opt);
           }),
           py::arg("scene"), py::arg("filename"), py::arg("snapshot_every"),
           py::arg("observable_every"), py::arg("parameters") = py::dict(),
           py::arg("resume") = false, py::arg("compress") = false, py::arg("live") = false,
           py::arg("last_step") = -1, py::arg("precision") = "float64",
           py::arg("profile_every") = 0, py::arg("profile_bin_width") = 1.0,
           py::arg("profile_delta") = 0.1, py::arg("host_walls") = false)
      .def_property_readonly("filename", &H5MDWriter::filename)
      .def_property_readonly("trigger", &H5MDWriter::trigger,
                             "The steps it writes at (either interval, and last_step).")
      .def_property_readonly("live_readable", &H5MDWriter::live_readable,
                             "True when the file is written in SWMR mode (readable while running)")
      .def_property_readonly("profile_nbins", &H5MDWriter::profile_nbins,
                             "slabs of the in-run sums (0: none)")
      .def(
          "append_host_walls",
          [](H5MDWriter& w, Index step, double time, const std::array<double, 3>& bottom,
             const std::array<double, 3>& top, const std::array<double, 3>& drag) {
            auto vec = [](const std::array<double, 3>& a, const char* name) {
              for (double c : a) require_finite(name, c);
              return Vec3(a[0], a[1], a[2]);
            };
            w.append_host_walls(step, time, vec(bottom, "stress_bottom"), vec(top, "stress_top"),
                                vec(drag, "drag_force"));
          },
          py::arg("step"), py::arg("time"), py::arg("stress_bottom"), py::arg("stress_top"),
          py::arg("drag_force"),
          "One sample of the host's walls (host_walls=True): the stress on the bottom and the "
          "top wall (force on the wall / (Lx Lz): shear x, normal y, z) and the total drag on "
          "the suspension, to /observables/wall_stress_bottom, wall_stress_top, drag_force.")
      .def("flush", &H5MDWriter::flush)
      .def("close", &H5MDWriter::close, py::arg("complete") = true,
           "Closes the run file (marked complete unless complete=False, after a failure); "
           "the writer cannot write afterwards.");

  py::class_<ProfileSampler, Engine, std::shared_ptr<ProfileSampler>>(
      m, "ProfileSampler",
      "In-run coarse-graining: at each sample, the per-bin sums of the y-profiles from the "
      "engine's state (the analysis' own per-frame code), appended by `writer` (made with "
      "profile_every > 0) to /observables/profile_sums. An operation of the scene: "
      "scene.add_operation(sampler, sampler.trigger).")
      .def(py::init<std::shared_ptr<H5MDWriter>>(), py::arg("writer"))
      .def_property_readonly("trigger", &ProfileSampler::trigger,
                             "Every profile_every steps, and the writer's last_step.");

  py::register_exception<BlowUp>(m, "BlowUpError", PyExc_RuntimeError);
  py::class_<SanityCheck, Engine, std::shared_ptr<SanityCheck>>(
      m, "SanityCheck",
      "Stops the run (BlowUpError naming the step, particle or pair and the likely cause) "
      "when a position, velocity, force or torque is not finite, a pair of the scene's "
      "neighbour list overlaps by more than max_overlap a' (check_overlaps), or a particle "
      "Stokes number exceeds stokes_factor x the nominal one. An operation of the scene "
      "(scene.add_operation(check)). check_overlaps defaults to whether `pairs` is given (the form "
      "of old scripts: "
      "any PairForces turns the overlap check on; the list is the scene's).")
      .def(py::init([](std::shared_ptr<const PairForces> pairs, double max_overlap,
                       double stokes_factor, std::optional<bool> check_overlaps) {
             return std::make_shared<SanityCheck>(check_overlaps.value_or(pairs != nullptr),
                                                  max_overlap, stokes_factor);
           }),
           py::arg("pairs") = nullptr, py::arg("max_overlap") = 0.1,
           py::arg("stokes_factor") = 100.0, py::kw_only(), py::arg("check_overlaps") = py::none())
      .def_property_readonly("scans", &SanityCheck::scans,
                             "full scans of the pair list so far (the rest skipped by a bound)");

  py::class_<CheckpointWriter, Engine, std::shared_ptr<CheckpointWriter>>(
      m, "CheckpointWriter",
      "Writes the scene's checkpoint (save_checkpoint) when its trigger fires; add it with "
      "Scene.add_after_step, so that it sees complete steps.")
      .def(py::init<std::string>(), py::arg("filename"))
      .def_property_readonly("filename", &CheckpointWriter::filename)
      .def_property_readonly("last_step", &CheckpointWriter::last_step,
                             "Scene.step of its last checkpoint (-1: none yet).");
  m.def(
      "save_checkpoint",
      [](const Scene& scene, const std::string& filename) { save_checkpoint(scene, filename); },
      py::arg("scene"), py::arg("filename"),
      "Atomically writes the scene's state between two steps (with its contact springs and "
      "squeeze impulses).");
  m.def(
      "save_checkpoint",
      [](const Scene& scene, std::shared_ptr<PairForces> pairs, const std::string& filename) {
        save_checkpoint(capture_checkpoint(scene, pairs.get()), filename);
      },
      py::arg("scene"), py::arg("pairs"), py::arg("filename"),
      "The form of old scripts: `pairs` is not needed (the scene holds the per-pair state); "
      "None leaves the contact springs and squeeze impulses out.");
  m.def(
      "restore_checkpoint",
      [](Scene& scene, const std::string& filename) { restore_checkpoint(scene, filename); },
      py::arg("scene"), py::arg("filename"),
      "Restores a checkpoint into a scene built with the same particles (and its contact "
      "springs and squeeze impulses into the scene's neighbour list).");
  m.def(
      "restore_checkpoint",
      [](Scene& scene, std::shared_ptr<PairForces> pairs, const std::string& filename) {
        restore_checkpoint(load_checkpoint(filename), scene, pairs.get());
      },
      py::arg("scene"), py::arg("pairs"), py::arg("filename"),
      "The form of old scripts: `pairs` is not needed (the scene holds the per-pair state); "
      "None restores without the contact springs and squeeze impulses (a scene that has not "
      "run yet then starts with none).");

  py::class_<Packing>(m, "Packing")
      .def_readonly("box", &Packing::box)
      .def_property_readonly(
          "x",
          [](const Packing& p) {
            py::array_t<double> a({static_cast<py::ssize_t>(p.x.size()), py::ssize_t{3}});
            auto r = a.mutable_unchecked<2>();
            for (std::size_t i = 0; i < p.x.size(); ++i)
              for (int d = 0; d < 3; ++d) r(static_cast<py::ssize_t>(i), d) = p.x[i][d];
            return a;
          })
      .def_readonly("radius", &Packing::radius)
      .def_readonly("species", &Packing::species)
      .def_readonly("phi", &Packing::phi)
      .def_readonly("min_gap", &Packing::min_gap)
      .def_readonly("iterations", &Packing::iterations);

  m.attr("MAX_PACKING_PHI") = PackingParams::max_phi();
  m.def("compress_to", &compress_to, py::arg("scene"), py::arg("phi"), py::arg("strain"),
        py::arg("max_overlap") = 0.1, py::call_guard<py::gil_scoped_release>(),
        "Compresses a sheared scene affinely (Ly shrinks, the particles follow) to volume "
        "fraction phi over `strain`, running its engines; the clock restarts at 0. Dense starts "
        "beyond the packers' reach.");
  m.def("sphere_packing_of", &sphere_packing_of, py::arg("scene"),
        "The scene's spheres (no rods) as a Packing, for a scene built from it.");
  m.def("rod_packing_of", &rod_packing_of, py::arg("scene"),
        "The scene's rods and free spheres as a RodPacking, for a scene built from it.");
  m.def(
      "random_packing",
      [](double phi, std::optional<Index> n, std::optional<std::vector<double>> box,
         std::vector<double> aspect, std::uint64_t seed, double size_ratio) {
        PackingParams p;
        p.phi = phi;
        p.seed = seed;
        p.size_ratio = size_ratio;
        p.validate();
        if (n && box) throw InputError("give either n or box, not both");
        Box b;
        Index count = 0;
        if (box) {
          if (box->size() != 3) throw InputError("box must be [Lx, Ly, Lz]");
          b = Box((*box)[0], (*box)[1], (*box)[2]);
          count = particles_for_phi(b, p);
        } else {
          if (!n) throw InputError("give n (number of particles) or box");
          if (aspect.size() != 3) throw InputError("aspect must be [ax, ay, az]");
          count = *n;
          b = box_for_particles(count, p, Vec3(aspect[0], aspect[1], aspect[2]));
        }
        py::gil_scoped_release release;
        return random_packing(b, count, p);
      },
      py::arg("phi"), py::arg("n") = py::none(), py::arg("box") = py::none(),
      py::arg("aspect") = std::vector<double>{1, 1, 1}, py::arg("seed") = 1,
      py::arg("size_ratio") = PackingParams{}.size_ratio,
      "Random overlap-free 1:size_ratio bidisperse packing (equal numbers) at volume fraction "
      "phi, with n particles in a box of the given aspect, or as many as fill `box`.");
}
