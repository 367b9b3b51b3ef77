// numpy views on the engine's arrays (no copies), shared by the export_*.cpp files.
#pragma once

#include <pybind11/numpy.h>

#include <vector>

#include "core/types.hpp"

namespace densus::python {

namespace py = pybind11;

// [N, 3] float64 view on a vector of Vec3, kept alive by `owner`.
inline py::array vec3_view(std::vector<Vec3>& v, py::handle owner) {
  return py::array_t<double>({static_cast<py::ssize_t>(v.size()), py::ssize_t{3}},
                             {py::ssize_t{sizeof(Vec3)}, py::ssize_t{sizeof(double)}},
                             v.empty() ? nullptr : v.data()->data(), owner);
}

// [N, 3, 3] float64 view on a vector of row-major Mat3.
inline py::array mat3_view(std::vector<Mat3>& v, py::handle owner) {
  return py::array_t<double>(
      {static_cast<py::ssize_t>(v.size()), py::ssize_t{3}, py::ssize_t{3}},
      {py::ssize_t{sizeof(Mat3)}, py::ssize_t{3 * sizeof(double)}, py::ssize_t{sizeof(double)}},
      v.empty() ? nullptr : v.data()->data(), owner);
}

// [N] view on a vector of scalars.
template <class T>
py::array scalar_view(std::vector<T>& v, py::handle owner) {
  return py::array_t<T>({static_cast<py::ssize_t>(v.size())}, {py::ssize_t{sizeof(T)}}, v.data(),
                        owner);
}

}  // namespace densus::python
