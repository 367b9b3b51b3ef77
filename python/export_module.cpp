// The only translation units that include pybind11 are python/export_*.cpp.
#include <omp.h>
#include <pybind11/pybind11.h>

#include "core/errors.hpp"
#include "core/version.hpp"
#include "h5/h5.hpp"

namespace py = pybind11;

void export_core(py::module_& m);
void export_engines(py::module_& m);
void export_io(py::module_& m);
void export_bodies(py::module_& m);
void export_kernels(py::module_& m);
void export_parameters(py::module_& m);
void export_walls(py::module_& m);

PYBIND11_MODULE(_densus, m) {
  m.doc() = "densus: DEM of dense non-Brownian suspensions (C++ engine). Units: a = eta = rho = 1.";
  m.attr("__version__") = densus::version();
  // Bad input raises ValueError naming the parameter and its allowed range.
  py::register_exception<densus::InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<densus::h5::Error>(m, "FileError", PyExc_OSError);
  m.def(
      "set_num_threads",
      [](int n) {
        densus::require(n >= 1, "threads", n, ">= 1");
        omp_set_num_threads(n);
      },
      py::arg("n"), "Number of OpenMP threads for the engine's loops.");
  m.def("get_num_threads", [] { return omp_get_max_threads(); });
  export_core(m);
  export_engines(m);
  export_io(m);
  export_bodies(m);
  export_kernels(m);
  export_parameters(m);
  export_walls(m);
}
