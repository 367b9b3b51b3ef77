// Batch access to the densus force kernels over numpy arrays, for engines that live outside a
// densus Scene (the YADE package, yade-pkg/). One implementation of the physics: these
// functions only loop over arrays and call the kernels of engine/forces/.
//
// Also: the gather/scatter between YADE's Python objects and numpy arrays, done here through
// the Python C API because a Python-level loop costs more per body (bench/yade/), and the
// hooks that let the densus H5MD writer be fed from a state computed elsewhere. The implicit
// squeeze of a YADE step is in export_yade.cpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "core/neighbour_list.hpp"
#include "core/scene.hpp"
#include "forces/lubrication.hpp"
#include "forces/pair_geometry.hpp"
#include "forces/stokes_drag.hpp"

namespace py = pybind11;
using namespace densus;

void export_yade(py::module_& kernels);  // export_yade.cpp: the implicit squeeze of a YADE step
// export_wall_lubrication.cpp: the sphere-plane lubrication
void export_wall_lubrication(py::module_& kernels);

namespace {

using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

std::vector<Vec3> read_vec3(const CArray& a, py::ssize_t n, const char* name) {
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != 3)
    throw InputError(std::string(name) + " must have shape (" + std::to_string(n) + ", 3)");
  std::vector<Vec3> out(static_cast<std::size_t>(n));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i) {
    out[static_cast<std::size_t>(i)] = Vec3(r(i, 0), r(i, 1), r(i, 2));
    for (int d = 0; d < 3; ++d) require_finite(name, r(i, d));
  }
  return out;
}

std::vector<double> read_radii(const CArray& a) {
  if (a.ndim() != 1) throw InputError("radius must be a 1-d array");
  std::vector<double> out(static_cast<std::size_t>(a.shape(0)));
  auto r = a.unchecked<1>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    require_positive("radius", r(i));
    out[static_cast<std::size_t>(i)] = r(i);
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

py::array_t<double> to_array(const Mat3& m) {
  py::array_t<double> a({py::ssize_t{3}, py::ssize_t{3}});
  auto r = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m(i, j);
  return a;
}

LubricationParams make_params(double eta, double h_c, double h_out, bool log_term,
                              bool ambient_strain) {
  LubricationParams p;
  p.eta = eta;
  p.h_c = h_c;
  p.h_out = h_out;
  p.log_term = log_term;
  p.ambient_strain = ambient_strain;
  p.validate();
  return p;
}

// The imposed flow whose strain rate the ambient-strain form needs (SPEC §3.2 variant).
const Flow* strain_flow(const LubricationParams& p, const std::shared_ptr<Flow>& flow) {
  if (p.ambient_strain && !flow)
    throw InputError("lubrication ambient_strain needs the imposed flow (flow=...)");
  return p.ambient_strain ? flow.get() : nullptr;
}

// A periodic box with Lees-Edwards images: the same lattice of images as YADE's sheared
// parallelepiped cell whose second edge is (offset, Ly, 0).
Box make_box(const std::vector<double>& edges, double le_offset, double le_velocity) {
  if (edges.size() != 3) throw InputError("box must be [Lx, Ly, Lz]");
  Box b(edges[0], edges[1], edges[2]);
  require_finite("le_offset", le_offset);
  require_finite("le_velocity", le_velocity);
  b.set_le_offset(le_offset);
  b.set_le_velocity(le_velocity);
  return b;
}

struct PairResult {
  std::vector<Vec3> f, t;
  Mat3 virial = Mat3::Zero();  // sum over pairs of r_ij (x) F_ij, F_ij the force on j
  std::vector<Mat3> stress;    // per-particle S_i = -(1/2) sum_j r_ij (x) F_ij (if asked)
  Index pairs = 0;             // pairs within the outer cut-off
};

// Lubrication of pair (i, j) from wrapped positions and lab-frame velocities; adds into r.
// flow: the imposed flow for ambient_strain (n.E.n at the pair's mid-point), else null.
void add_pair(const LubricationParams& lp, const Flow* flow, const Box& box, const Particles& p,
              Index i, Index j, PairResult& r, bool stress) {
  const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
  Vec3 d = p.x[uj] - p.x[ui];
  const int ky = box.minimum_image(d);
  Vec3 dv = p.v[uj] - p.v[ui];
  box.image_velocity(dv, ky);
  const double dist = d.norm();
  if (dist <= 0)
    throw InputError("two spheres at the same position (ids " + std::to_string(i) + ", " +
                     std::to_string(j) + ")");
  const PairGeometry g =
      make_pair_geometry(d, dist, dv, p.radius[ui], p.radius[uj], p.w[ui], p.w[uj]);
  const double nEn = flow ? normal_strain_rate(g.n, flow->dux_dy(p.x[ui].y() + 0.5 * d.y())) : 0.0;
  PairForce pf;
  if (!lubrication_force(lp, g, pf, nEn)) return;
  ++r.pairs;
  r.f[ui] += pf.f_i;
  r.f[uj] -= pf.f_i;
  r.t[ui] += pf.torque_i;
  r.t[uj] += pf.torque_j;
  const Mat3 w = d * (-pf.f_i).transpose();
  r.virial += w;
  if (stress) {
    r.stress[ui] -= 0.5 * w;
    r.stress[uj] -= 0.5 * w;
  }
}

py::dict result_dict(const PairResult& r, bool stress) {
  py::dict out;
  out["force"] = to_array(r.f);
  out["torque"] = to_array(r.t);
  out["virial"] = to_array(r.virial);
  out["pairs"] = r.pairs;
  if (stress) {
    py::array_t<double> s(
        {static_cast<py::ssize_t>(r.stress.size()), py::ssize_t{3}, py::ssize_t{3}});
    auto o = s.mutable_unchecked<3>();
    for (std::size_t i = 0; i < r.stress.size(); ++i)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) o(static_cast<py::ssize_t>(i), a, b) = r.stress[i](a, b);
    out["stress"] = s;
  }
  return out;
}

// Lubrication over every pair within the outer cut-off, found by the densus cell list, for
// spheres given by (unwrapped) positions, lab-frame velocities and spins. Keeps the neighbour
// list between calls (rebuilt only when the skin criterion says so). `group` >= 0 marks
// members of one rigid body (a YADE clump): they are never paired.
class LubricationBatch {
 public:
  LubricationBatch(double eta, double h_c, double h_out, bool log_term, bool ambient_strain,
                   double skin)
      : params_(make_params(eta, h_c, h_out, log_term, ambient_strain)), list_(skin, h_out) {
    require_non_negative("skin", skin);
  }

  py::dict compute(const std::vector<double>& edges, double le_offset, double le_velocity,
                   const CArray& x, const CArray& v, const CArray& w, const CArray& radius,
                   std::optional<IArray> group, bool stress, std::shared_ptr<Flow> flow) {
    const Flow* sf = strain_flow(params_, flow);
    const Box box = make_box(edges, le_offset, le_velocity);
    load(box, x, v, w, radius, group);
    PairResult r;
    {
      py::gil_scoped_release release;
      if (list_.needs_rebuild(p_, box)) list_.build(p_, box);
      const auto n = static_cast<std::size_t>(p_.size());
      r.f.assign(n, Vec3::Zero());
      r.t.assign(n, Vec3::Zero());
      if (stress) r.stress.assign(n, Mat3::Zero());
      const auto& off = list_.offsets();
      const auto& partners = list_.partners();
      for (Index i = 0; i < p_.size(); ++i)
        for (auto k = off[static_cast<std::size_t>(i)]; k < off[static_cast<std::size_t>(i) + 1];
             ++k)
          add_pair(params_, sf, box, p_, i, partners[static_cast<std::size_t>(k)], r, stress);
    }
    return result_dict(r, stress);
  }

  std::int64_t builds() const { return list_.builds(); }

 private:
  void load(const Box& box, const CArray& x, const CArray& v, const CArray& w, const CArray& radius,
            const std::optional<IArray>& group) {
    p_.radius = read_radii(radius);
    const auto n = static_cast<py::ssize_t>(p_.radius.size());
    p_.x = read_vec3(x, n, "positions");
    p_.v = read_vec3(v, n, "velocities");
    p_.w = read_vec3(w, n, "angular velocities");
    p_.image.assign(static_cast<std::size_t>(n), Vec3i::Zero());
    p_.body.assign(static_cast<std::size_t>(n), -1);
    if (group) {
      if (group->ndim() != 1 || group->shape(0) != n)
        throw InputError("group must have shape (" + std::to_string(n) + ",)");
      auto g = group->unchecked<1>();
      for (py::ssize_t i = 0; i < n; ++i)
        p_.body[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(g(i));
    }
    // The cell list wants wrapped positions; wrapping also moves the velocity into the frame
    // of the image that is kept (Lees-Edwards), so relative velocities stay right.
    for (std::size_t i = 0; i < p_.x.size(); ++i) box.wrap(p_.x[i], p_.v[i], p_.image[i]);
  }

  LubricationParams params_;
  NeighbourList list_;
  Particles p_;
};

py::dict lubrication_pairs(const std::vector<double>& edges, double le_offset, double le_velocity,
                           const CArray& x, const CArray& v, const CArray& w, const CArray& radius,
                           const IArray& pairs, double eta, double h_c, double h_out, bool log_term,
                           bool stress, bool ambient_strain, std::shared_ptr<Flow> flow) {
  const LubricationParams lp = make_params(eta, h_c, h_out, log_term, ambient_strain);
  const Flow* sf = strain_flow(lp, flow);
  const Box box = make_box(edges, le_offset, le_velocity);
  Particles p;
  p.radius = read_radii(radius);
  const auto n = static_cast<py::ssize_t>(p.radius.size());
  p.x = read_vec3(x, n, "positions");
  p.v = read_vec3(v, n, "velocities");
  p.w = read_vec3(w, n, "angular velocities");
  p.image.assign(p.x.size(), Vec3i::Zero());
  for (std::size_t i = 0; i < p.x.size(); ++i) box.wrap(p.x[i], p.v[i], p.image[i]);
  if (pairs.ndim() != 2 || pairs.shape(1) != 2) throw InputError("pairs must have shape (M, 2)");
  auto pr = pairs.unchecked<2>();
  PairResult r;
  r.f.assign(p.x.size(), Vec3::Zero());
  r.t.assign(p.x.size(), Vec3::Zero());
  if (stress) r.stress.assign(p.x.size(), Mat3::Zero());
  for (py::ssize_t k = 0; k < pairs.shape(0); ++k) {
    const Index i = pr(k, 0), j = pr(k, 1);
    if (i < 0 || j < 0 || i >= n || j >= n || i == j)
      throw InputError("pairs[" + std::to_string(k) + "] = (" + std::to_string(i) + ", " +
                       std::to_string(j) + ") is invalid: must be two different indices in [0, " +
                       std::to_string(n) + ")");
    add_pair(lp, sf, box, p, i, j, r, stress);
  }
  return result_dict(r, stress);
}

py::tuple stokes_drag_batch(const Flow& flow, const CArray& x, const CArray& v, const CArray& w,
                            const CArray& radius, double eta) {
  require_positive("eta", eta);
  const std::vector<double> a = read_radii(radius);
  const auto n = static_cast<py::ssize_t>(a.size());
  const std::vector<Vec3> X = read_vec3(x, n, "positions"), V = read_vec3(v, n, "velocities"),
                          W = read_vec3(w, n, "angular velocities");
  std::vector<Vec3> f(a.size()), t(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    const DragForce d =
        stokes_drag(eta, a[i], flow.velocity(X[i]), flow.rotation(X[i]), V[i], W[i]);
    f[i] = d.f;
    t[i] = d.t;
  }
  return py::make_tuple(to_array(f), to_array(t));
}

// ---- YADE's Python objects <-> numpy, through the C API ----------------------------------

// Reads a 3-vector (YADE's minieigen Vector3, or any sequence of 3 numbers) into out.
void read_triplet(PyObject* vec, double* out) {
  for (Py_ssize_t d = 0; d < 3; ++d) {
    PyObject* c = PySequence_GetItem(vec, d);
    if (!c) throw py::error_already_set();
    out[d] = PyFloat_AsDouble(c);
    Py_DECREF(c);
    if (out[d] == -1.0 && PyErr_Occurred()) throw py::error_already_set();
  }
}

// states: sequence of N YADE State objects (b.state). Returns pos, vel, angVel as [N, 3].
py::tuple gather_states(const py::sequence& states) {
  const auto n = static_cast<py::ssize_t>(py::len(states));
  py::array_t<double> X({n, py::ssize_t{3}}), V({n, py::ssize_t{3}}), W({n, py::ssize_t{3}});
  double *px = X.mutable_data(), *pv = V.mutable_data(), *pw = W.mutable_data();
  const py::str s_pos("pos"), s_vel("vel"), s_ang("angVel");
  for (py::ssize_t i = 0; i < n; ++i) {
    const py::object st = states[static_cast<std::size_t>(i)];
    read_triplet(st.attr(s_pos).ptr(), px + 3 * i);
    read_triplet(st.attr(s_vel).ptr(), pv + 3 * i);
    read_triplet(st.attr(s_ang).ptr(), pw + 3 * i);
  }
  return py::make_tuple(X, V, W);
}

// Calls add(ids[k], (F[k,0], F[k,1], F[k,2])) for every non-zero row: O.forces.addF / addT.
// A tuple converts to YADE's Vector3 on the way in, 3x cheaper than building a Vector3.
void scatter(const py::object& add, const IArray& ids, const CArray& F) {
  const auto n = ids.shape(0);
  if (ids.ndim() != 1 || F.ndim() != 2 || F.shape(0) != n || F.shape(1) != 3)
    throw InputError("scatter: ids (M,) and values (M, 3) must match");
  auto id = ids.unchecked<1>();
  auto f = F.unchecked<2>();
  PyObject* fn = add.ptr();
  for (py::ssize_t k = 0; k < n; ++k) {
    if (f(k, 0) == 0.0 && f(k, 1) == 0.0 && f(k, 2) == 0.0) continue;  // nothing to add
    PyObject* res = PyObject_CallFunction(fn, "L(ddd)", static_cast<long long>(id(k)), f(k, 0),
                                          f(k, 1), f(k, 2));
    if (!res) throw py::error_already_set();
    Py_DECREF(res);
  }
}

// ---- feeding the densus H5MD writer from a state computed elsewhere ---------------------

void load_state(Scene& s, const CArray& x, const CArray& v, const CArray& w,
                py::array_t<std::int32_t, py::array::c_style | py::array::forcecast> image,
                std::optional<CArray> stress_contact, std::optional<CArray> stress_lubrication,
                const CArray& virial_contact, const CArray& virial_lubrication, Index contacts,
                Index step, double time, double le_offset) {
  auto& p = s.particles;
  const auto n = static_cast<py::ssize_t>(p.size());
  p.x = read_vec3(x, n, "positions");
  p.v = read_vec3(v, n, "velocities");
  p.w = read_vec3(w, n, "angular velocities");
  // The writer reports v + f dt/(2m) (half-step correction): these are full-step values.
  for (auto& f : p.f) f.setZero();
  for (auto& t : p.t) t.setZero();
  if (image.ndim() != 2 || image.shape(0) != n || image.shape(1) != 3)
    throw InputError("image must have shape (N, 3)");
  auto im = image.unchecked<2>();
  for (py::ssize_t i = 0; i < n; ++i)
    p.image[static_cast<std::size_t>(i)] = Vec3i(im(i, 0), im(i, 1), im(i, 2));
  auto load_mats = [n](std::vector<Mat3>& dst, const std::optional<CArray>& a, const char* name) {
    dst.assign(static_cast<std::size_t>(n), Mat3::Zero());
    if (!a) return;
    if (a->ndim() != 3 || a->shape(0) != n || a->shape(1) != 3 || a->shape(2) != 3)
      throw InputError(std::string(name) + " must have shape (N, 3, 3)");
    auto r = a->unchecked<3>();
    for (py::ssize_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c)
        for (int d = 0; d < 3; ++d) dst[static_cast<std::size_t>(i)](c, d) = r(i, c, d);
  };
  load_mats(p.stress_contact, stress_contact, "stress_contact");
  load_mats(p.stress_lubrication, stress_lubrication, "stress_lubrication");
  auto mat = [](const CArray& a, const char* name) {
    if (a.ndim() != 2 || a.shape(0) != 3 || a.shape(1) != 3)
      throw InputError(std::string(name) + " must have shape (3, 3)");
    auto r = a.unchecked<2>();
    Mat3 m;
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 3; ++d) m(c, d) = r(c, d);
    return m;
  };
  s.sums.clear();
  s.sums.virial_contact = mat(virial_contact, "virial_contact");
  s.sums.virial_lubrication = mat(virial_lubrication, "virial_lubrication");
  s.sums.contacts = contacts;
  s.set_clock(step, time);
  s.box.set_le_offset(le_offset);
}

}  // namespace

void export_kernels(py::module_& parent) {
  auto m = parent.def_submodule(
      "kernels",
      "The densus force kernels over numpy arrays, for engines outside a densus Scene "
      "(yade-pkg/). Forces on each sphere; torques about its centre; virial = sum over pairs "
      "of r_ij (x) F_ij (F_ij the force on j), so that sigma = -virial / V.");
  m.attr("HAS_AMBIENT_STRAIN") = true;  // SPEC §3.2 variant v_n - h n.E.n (needs flow=)

  m.def("stokes_drag", &stokes_drag_batch, py::arg("flow"), py::arg("x"), py::arg("v"),
        py::arg("w"), py::arg("radius"), py::arg("eta") = 1.0,
        "Stokes drag F = 6 pi eta a (U(x) - v) and torque T = 8 pi eta a^3 (Omega(x) - w) "
        "relative to a densus flow (SPEC §3.1); returns (F, T), each (N, 3).");

  m.def("lubrication_pairs", &lubrication_pairs, py::arg("box"), py::arg("le_offset"),
        py::arg("le_velocity"), py::arg("x"), py::arg("v"), py::arg("w"), py::arg("radius"),
        py::arg("pairs"), py::arg("eta") = 1.0, py::arg("h_c") = 1e-3, py::arg("h_out") = 0.5,
        py::arg("log_term") = true, py::arg("stress") = false, py::arg("ambient_strain") = false,
        py::arg("flow") = py::none(),
        "Regularised lubrication (SPEC §3.2) of the listed pairs (M, 2) in a periodic box "
        "[Lx, Ly, Lz] with Lees-Edwards offset/velocity; returns a dict with force, torque "
        "(N, 3), virial (3, 3), pairs (count within h_out) and, if stress, per-sphere S_i. "
        "ambient_strain: squeeze on v_n - h n.E.n of `flow` at the pair's mid-point.");

  py::class_<LubricationBatch>(
      m, "LubricationBatch",
      "Regularised lubrication (SPEC §3.2) over every pair within h_out (densus cell list, "
      "kept between calls with a skin). compute() takes unwrapped positions, lab-frame "
      "velocities and spins; group >= 0 marks members of one rigid body (never paired).")
      .def(py::init<double, double, double, bool, bool, double>(), py::arg("eta") = 1.0,
           py::arg("h_c") = 1e-3, py::arg("h_out") = 0.5, py::arg("log_term") = true,
           py::arg("ambient_strain") = false, py::arg("skin") = 0.3)
      .def("compute", &LubricationBatch::compute, py::arg("box"), py::arg("le_offset"),
           py::arg("le_velocity"), py::arg("x"), py::arg("v"), py::arg("w"), py::arg("radius"),
           py::arg("group") = py::none(), py::arg("stress") = false, py::arg("flow") = py::none())
      .def_property_readonly("builds", &LubricationBatch::builds);

  m.def("gather_states", &gather_states, py::arg("states"),
        "pos, vel, angVel of a sequence of YADE State objects as three (N, 3) arrays.");
  m.def("scatter", &scatter, py::arg("add"), py::arg("ids"), py::arg("values"),
        "Calls add(ids[k], tuple(values[k])) for each non-zero row (O.forces.addF / addT).");

  m.def("load_state", &load_state, py::arg("scene"), py::arg("x"), py::arg("v"), py::arg("w"),
        py::arg("image"), py::arg("stress_contact"), py::arg("stress_lubrication"),
        py::arg("virial_contact"), py::arg("virial_lubrication"), py::arg("contacts"),
        py::arg("step"), py::arg("time"), py::arg("le_offset"),
        "Puts a state computed elsewhere (full-step velocities, per-sphere stresses, pair "
        "virials) into a densus Scene so that its H5MDWriter writes it.");
  m.def(
      "apply", [](Engine& e, Scene& s) { e.apply(s); }, py::arg("engine"), py::arg("scene"),
      "Applies one densus engine to the scene once (e.g. an H5MDWriter after load_state).");
  m.def(
      "set_lees_edwards_offset",
      [](Scene& s, double offset) {
        require_finite("le_offset", offset);
        s.box.set_le_offset(offset);
      },
      py::arg("scene"), py::arg("offset"));
  m.def(
      "set_clock",
      [](Scene& s, Index step, double time) {
        require(step >= 0, "step", static_cast<double>(step), ">= 0");
        s.set_clock(step, time);
      },
      py::arg("scene"), py::arg("step"), py::arg("time"));
  m.def(
      "images",
      [](const Scene& s) {
        py::array_t<std::int32_t> a({static_cast<py::ssize_t>(s.particles.size()), py::ssize_t{3}});
        auto r = a.mutable_unchecked<2>();
        for (Index i = 0; i < s.particles.size(); ++i)
          for (int d = 0; d < 3; ++d) r(i, d) = s.particles.image[static_cast<std::size_t>(i)][d];
        return a;
      },
      py::arg("scene"), "Periodic image counters of the spheres, (N, 3).");
  export_yade(m);
  export_wall_lubrication(m);
}
