// The run-parameter table (common/params/parameter_table.hpp) and the model constants, for
// python/densus/parameters.py: the scripts' options, checks and resume check follow from it.
#include <pybind11/pybind11.h>

#include <cmath>
#include <string>

#include "params/model.hpp"
#include "params/parameter_table.hpp"

namespace py = pybind11;
using namespace densus;

namespace {

const char* type_name(params::Type t) {
  switch (t) {
    case params::Type::real:
      return "real";
    case params::Type::integer:
      return "integer";
    case params::Type::flag:
      return "flag";
    case params::Type::text:
      return "text";
    case params::Type::list:
      return "list";
  }
  return "?";
}

py::object number_or_none(double v) {
  return std::isnan(v) ? py::object(py::none()) : py::object(py::float_(v));
}

py::str str(std::string_view s) { return py::str(std::string(s)); }

}  // namespace

void export_parameters(py::module_& m) {
  m.attr("CONTACT_STIFFNESS") = model::contact_stiffness;
  m.attr("RADIUS_SMALL") = model::radius_small;
  m.attr("SIZE_RATIO") = model::size_ratio;
  py::list table;
  for (const auto& p : params::table) {
    py::dict d;
    d["name"] = str(p.name);
    d["type"] = type_name(p.type);
    d["option"] = str(p.option);
    d["scripts"] = str(p.scripts);
    d["default"] = number_or_none(p.default_value);
    d["default_text"] = str(p.default_text);
    d["absent"] = number_or_none(p.absent);
    d["absent_text"] = str(p.absent_text);
    d["unit"] = str(p.unit);
    d["range"] = py::make_tuple(p.lo, p.hi, p.lo_open, p.hi_open);
    d["allowed"] = str(p.allowed);
    d["choices"] = str(p.choices);
    d["help"] = str(p.help);
    d["may_differ_on_resume"] = p.may_differ_on_resume;
    table.append(d);
  }
  m.attr("RUN_PARAMETERS") = table;
}
