// The implicit squeeze of a step taken by another code (YADE: yade-pkg/densus_yade/implicit.py),
// solved by densus' own LubricationSplitting (integrate/lubrication_splitting.hpp) on a densus
// Scene that mirrors the host's bodies. Per host step the mirror is loaded with the host's
// state (positions, half-step velocities, rod orientations and angular momenta) and the host's
// other forces of the step; the pair engine then lists the squeeze pairs (and applies the rest
// of the lubrication), the splitting finds the impulses for the velocities that the other
// forces give at the end of the step and adds them as forces. What comes back is the densus
// part of the step's force, so that the host's kick v += dt F / m with it added is the native
// implicit update. Also the readers of YADE's Python objects this needs (through the C API),
// and the loading of rigid-body states for the H5MD writer (YADE clumps in the run file).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "core/scene.hpp"
#include "forces/pair_forces.hpp"
#include "integrate/lubrication_splitting.hpp"
#include "integrate/split_integrator.hpp"

namespace py = pybind11;
using namespace densus;

namespace {

using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

const double* rows(const CArray& a, py::ssize_t n, py::ssize_t width, const char* name) {
  if (a.ndim() != 2 || a.shape(0) != n || a.shape(1) != width)
    throw InputError(std::string(name) + " must have shape (" + std::to_string(n) + ", " +
                     std::to_string(width) + ")");
  return a.data();
}

const double* values(const CArray& a, py::ssize_t n, const char* name) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw InputError(std::string(name) + " must have shape (" + std::to_string(n) + ",)");
  return a.data();
}

Vec3 vec(const double* p) { return Vec3(p[0], p[1], p[2]); }

class HostSqueeze {
 public:
  HostSqueeze(py::object scene, std::shared_ptr<PairForces> pairs,
              std::shared_ptr<LubricationSplitting> split)
      : owner_(std::move(scene)),
        scene_(owner_.cast<Scene*>()),
        pairs_(std::move(pairs)),
        split_(std::move(split)) {
    const auto& forces = scene_->forces;
    if (forces.size() != 1 || forces[0] != pairs_)
      throw InputError("HostSqueeze: the mirror scene's forces must be [pairs] alone");
    auto integ = std::dynamic_pointer_cast<SplitIntegrator>(scene_->integrator());
    if (!integ || integ->squeeze() != split_)
      throw InputError("HostSqueeze: the mirror scene's integrator must be SplitIntegrator(split)");
  }

  // The rigid bodies as the host integrates them: 1/m of every sphere; mass, principal
  // moments and orientation frame of every body as the host's (its body frame need not be
  // densus' rod frame); member_offset: each member's offset from its body's centre in that
  // frame (rows of free spheres ignored).
  void set_masses(const CArray& inv_mass, const CArray& body_mass, const CArray& body_inertia,
                  const CArray& member_offset) {
    Particles& p = scene_->particles;
    RigidBodies& B = scene_->bodies;
    const auto n = static_cast<py::ssize_t>(p.size()), nb = static_cast<py::ssize_t>(B.size());
    const double* im = values(inv_mass, n, "inv_mass");
    const double* off = rows(member_offset, n, 3, "member_offset");
    for (py::ssize_t i = 0; i < n; ++i) {
      require(std::isfinite(im[i]) && im[i] > 0, "inv_mass", im[i], "finite and > 0");
      p.inv_mass[static_cast<std::size_t>(i)] = im[i];
    }
    const double* bm = values(body_mass, nb, "body_mass");
    const double* bi = rows(body_inertia, nb, 3, "body_inertia");
    for (py::ssize_t b = 0; b < nb; ++b) {
      require(std::isfinite(bm[b]) && bm[b] > 0, "body_mass", bm[b], "finite and > 0");
      for (int d = 0; d < 3; ++d)
        require(std::isfinite(bi[3 * b + d]) && bi[3 * b + d] > 0, "body_inertia", bi[3 * b + d],
                "finite and > 0");
      const auto k = static_cast<std::size_t>(b);
      B.mass[k] = bm[b];
      B.inertia[k] = vec(bi + 3 * b);
      for (Index m = 0; m < B.count[k]; ++m)
        B.offset[static_cast<std::size_t>(B.first_offset[k] + m)] = vec(off + 3 * (B.first[k] + m));
    }
  }

  // One host step. x, v: unwrapped positions and lab-frame velocities of the spheres (rod
  // members: ignored, they follow their body); f_other, t_other: every other force and torque
  // of the step on each sphere (the host's kick beyond F/m included as a force); body_*: rods'
  // centres, velocities, angular momenta (lab frame) and orientations (w, x, y, z, of the
  // body frame of set_masses). The shear frame: U = 0 at y = Ly/2 inside (the host's frame shifted
  // by le_velocity/2). Returns the densus force and torque of the step on each sphere, the
  // lubrication virial and the passes; with stress, the squeeze part of S_i.
  py::dict step(Index step, double time, double dt, double le_offset, double le_velocity,
                const CArray& x, const CArray& v, const CArray& f_other, const CArray& t_other,
                const CArray& body_x, const CArray& body_v, const CArray& body_l,
                const CArray& body_q, bool stress) {
    Scene& s = *scene_;
    Particles& p = s.particles;
    RigidBodies& B = s.bodies;
    const auto n = static_cast<py::ssize_t>(p.size()), nb = static_cast<py::ssize_t>(B.size());
    const double *px = rows(x, n, 3, "x"), *pv = rows(v, n, 3, "v");
    const double *pf = rows(f_other, n, 3, "f_other"), *pt = rows(t_other, n, 3, "t_other");
    const double *bx = rows(body_x, nb, 3, "body_x"), *bv = rows(body_v, nb, 3, "body_v");
    const double *bl = rows(body_l, nb, 3, "body_l"), *bq = rows(body_q, nb, 4, "body_q");
    s.set_clock(step, time);
    s.set_dt(dt);
    require_finite("le_offset", le_offset);
    require_finite("le_velocity", le_velocity);
    s.box.set_le_offset(le_offset);
    s.box.set_le_velocity(le_velocity);
    const Vec3 frame(0.5 * le_velocity, 0, 0);
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (p.body[k] >= 0) continue;
      p.x[k] = vec(px + 3 * i);
      p.v[k] = vec(pv + 3 * i) - frame;
      p.image[k] = Vec3i::Zero();
      s.box.wrap(p.x[k], p.v[k], p.image[k]);
    }
    for (py::ssize_t b = 0; b < nb; ++b) {
      const auto k = static_cast<std::size_t>(b);
      B.q[k] = Quat(bq[4 * b], bq[4 * b + 1], bq[4 * b + 2], bq[4 * b + 3]).normalized();
      B.x[k] = vec(bx + 3 * b);
      B.v[k] = vec(bv + 3 * b) - frame;
      B.L[k] = vec(bl + 3 * b);
      B.w[k] = B.angular_velocity(b, B.q[k], B.L[k]);
      B.image[k] = Vec3i::Zero();
      s.box.wrap(B.x[k], B.v[k], B.image[k]);
      B.place_members(p, s.box, b);
    }
    for (auto& f : p.f) f.setZero();
    for (auto& t : p.t) t.setZero();
    s.sums.clear();
    pairs_->apply(s);  // the lubrication but its squeeze; lists the squeeze pairs
    const std::vector<Vec3> own(p.f), own_t(p.t);
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      p.f[k] += vec(pf + 3 * i);
      p.t[k] += vec(pt + 3 * i);
    }
    const std::vector<Vec3> before(p.f);
    split_->apply(s);
    py::array_t<double> F({n, py::ssize_t{3}}), T({n, py::ssize_t{3}});
    double *of = F.mutable_data(), *ot = T.mutable_data();
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Vec3 f = own[k] + (p.f[k] - before[k]);
      const Vec3& t = own_t[k];  // the squeeze is central: no torque
      for (int d = 0; d < 3; ++d) {
        of[3 * i + d] = f[d];
        ot[3 * i + d] = t[d];
      }
    }
    py::dict out;
    out["force"] = F;
    out["torque"] = T;
    py::array_t<double> W({py::ssize_t{3}, py::ssize_t{3}});
    auto w = W.mutable_unchecked<2>();
    for (int a = 0; a < 3; ++a)
      for (int c = 0; c < 3; ++c) w(a, c) = s.sums.virial_lubrication(a, c);
    out["virial"] = W;
    out["sweeps"] = split_->last_sweeps();
    if (stress) out["stress"] = squeeze_stress(dt);
    return out;
  }

  // Squeeze pairs of the last step and their impulses: (i, j) and J (force J/dt on i along n).
  py::tuple last_pairs() const {
    const auto pairs = split_->ordered_pairs();
    const auto J = split_->impulses();
    py::array_t<std::int64_t> ij({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
    auto r = ij.mutable_unchecked<2>();
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      r(static_cast<py::ssize_t>(k), 0) = pairs[k].i;
      r(static_cast<py::ssize_t>(k), 1) = pairs[k].j;
    }
    return py::make_tuple(ij, py::array_t<double>(static_cast<py::ssize_t>(J.size()), J.data()));
  }

 private:
  // S_i = -(1/2) sum_j r_ij (x) F_ij over the squeeze pairs (as the splitting's own stress).
  py::array_t<double> squeeze_stress(double dt) const {
    const auto n = static_cast<py::ssize_t>(scene_->particles.size());
    py::array_t<double> S({n, py::ssize_t{3}, py::ssize_t{3}});
    double* o = S.mutable_data();
    std::fill(o, o + 9 * n, 0.0);
    const auto pairs = split_->ordered_pairs();
    const auto J = split_->impulses();
    for (std::size_t k = 0; k < pairs.size() && k < J.size(); ++k) {
      const SqueezePair& q = pairs[k];
      const Mat3 half = (0.5 * q.r * J[k] / dt) * q.n * q.n.transpose();
      for (const auto i : {q.i, q.j})
        for (int a = 0; a < 3; ++a)
          for (int c = 0; c < 3; ++c) o[9 * i + 3 * a + c] += half(a, c);
    }
    return S;
  }

  py::object owner_;  // keeps the mirror scene alive
  Scene* scene_;
  std::shared_ptr<PairForces> pairs_;
  std::shared_ptr<LubricationSplitting> split_;
};

// Components of attribute `name` of each object (YADE State: pos, vel, angMom: 3; ori: a
// Quaternion read as (w, x, y, z) from minieigen's (x, y, z, w) indexing).
py::array_t<double> gather_attribute(const py::sequence& objects, const std::string& name) {
  const auto n = static_cast<py::ssize_t>(py::len(objects));
  const bool quat = name == "ori";
  const py::ssize_t width = quat ? 4 : 3;
  py::array_t<double> A({n, width});
  double* a = A.mutable_data();
  const py::str key(name);
  for (py::ssize_t i = 0; i < n; ++i) {
    const py::object value = objects[static_cast<std::size_t>(i)].attr(key);
    for (py::ssize_t d = 0; d < width; ++d) {
      PyObject* c = PySequence_GetItem(value.ptr(), d);
      if (!c) throw py::error_already_set();
      const double x = PyFloat_AsDouble(c);
      Py_DECREF(c);
      if (x == -1.0 && PyErr_Occurred()) throw py::error_already_set();
      a[width * i + (quat ? (d + 1) % 4 : d)] = x;
    }
  }
  return A;
}

// get(id) (O.forces.f or O.forces.t) for every id, as an (N, 3) array.
py::array_t<double> gather_by_id(const py::object& get,
                                 const py::array_t<std::int64_t, py::array::c_style>& ids) {
  const auto n = ids.shape(0);
  py::array_t<double> A({n, py::ssize_t{3}});
  double* a = A.mutable_data();
  const std::int64_t* id = ids.data();
  for (py::ssize_t k = 0; k < n; ++k) {
    PyObject* value = PyObject_CallFunction(get.ptr(), "L", static_cast<long long>(id[k]));
    if (!value) throw py::error_already_set();
    for (Py_ssize_t d = 0; d < 3; ++d) {
      PyObject* c = PySequence_GetItem(value, d);
      if (!c) {
        Py_DECREF(value);
        throw py::error_already_set();
      }
      a[3 * k + d] = PyFloat_AsDouble(c);
      Py_DECREF(c);
    }
    Py_DECREF(value);
    if (PyErr_Occurred()) throw py::error_already_set();
  }
  return A;
}

// Rigid bodies of a state computed elsewhere, for the densus H5MD writer (after load_state):
// wrapped centres and their image counters, orientations (w, x, y, z; body e_x = rod axis),
// full-step velocities and angular velocities (L is set to I_lab W, so the writer reports W).
void load_bodies(Scene& s, const CArray& x,
                 const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& image,
                 const CArray& q, const CArray& v, const CArray& w) {
  RigidBodies& B = s.bodies;
  const auto nb = static_cast<py::ssize_t>(B.size());
  const double *px = rows(x, nb, 3, "body x"), *pq = rows(q, nb, 4, "body orientation");
  const double *pv = rows(v, nb, 3, "body velocity"), *pw = rows(w, nb, 3, "body angular velocity");
  if (image.ndim() != 2 || image.shape(0) != nb || image.shape(1) != 3)
    throw InputError("body image must have shape (" + std::to_string(nb) + ", 3)");
  const std::int32_t* im = image.data();
  for (py::ssize_t b = 0; b < nb; ++b) {
    const auto k = static_cast<std::size_t>(b);
    B.x[k] = vec(px + 3 * b);
    B.image[k] = Vec3i(im[3 * b], im[3 * b + 1], im[3 * b + 2]);
    B.q[k] = Quat(pq[4 * b], pq[4 * b + 1], pq[4 * b + 2], pq[4 * b + 3]).normalized();
    B.v[k] = vec(pv + 3 * b);
    B.w[k] = vec(pw + 3 * b);
    B.L[k] = B.inertia_lab(b) * B.w[k];
  }
}

}  // namespace

void export_yade(py::module_& kernels) {
  kernels.def("load_bodies", &load_bodies, py::arg("scene"), py::arg("x"), py::arg("image"),
              py::arg("orientation"), py::arg("velocity"), py::arg("angular_velocity"),
              "Puts rigid-body states computed elsewhere (wrapped centres, image counters, "
              "orientations w, x, y, z, full-step velocities) into a densus Scene for its "
              "H5MDWriter (after load_state).");
  py::class_<HostSqueeze>(
      kernels, "HostSqueeze",
      "The implicit squeeze (LubricationSplitting) of a step taken by another code, on a "
      "mirror densus Scene whose forces are [pairs] and integrator SplitIntegrator(split).")
      .def(py::init<py::object, std::shared_ptr<PairForces>,
                    std::shared_ptr<LubricationSplitting>>(),
           py::arg("scene"), py::arg("pairs"), py::arg("split"))
      .def("set_masses", &HostSqueeze::set_masses, py::arg("inv_mass"), py::arg("body_mass"),
           py::arg("body_inertia"), py::arg("member_offset"))
      .def("step", &HostSqueeze::step, py::arg("step"), py::arg("time"), py::arg("dt"),
           py::arg("le_offset"), py::arg("le_velocity"), py::arg("x"), py::arg("v"),
           py::arg("f_other"), py::arg("t_other"), py::arg("body_x"), py::arg("body_v"),
           py::arg("body_l"), py::arg("body_q"), py::arg("stress") = false,
           "Loads the host's state and other forces, solves the squeeze; returns force, torque "
           "(densus' part, per sphere), virial, sweeps (and stress: squeeze part of S_i).")
      .def("last_pairs", &HostSqueeze::last_pairs,
           "Squeeze pairs (M, 2) of the last step (mirror indices) and their impulses (M,).");
  kernels.def("gather_attribute", &gather_attribute, py::arg("objects"), py::arg("name"),
              "Attribute `name` of each object as an (N, 3) array ((N, 4) w, x, y, z for ori).");
  kernels.def("gather_by_id", &gather_by_id, py::arg("get"), py::arg("ids"),
              "get(id) for every id (O.forces.f / O.forces.t) as an (N, 3) array.");
}
