#include "profiles/wall_record.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/block_average.hpp"
#include "core/error.hpp"
#include "profiles/run_reader.hpp"

namespace densus::analysis {

namespace {

double parameter(const RunReader& run, const std::string& name) {
  const auto& n = run.parameters().numbers;
  const auto it = n.find(name);
  if (it == n.end() || !std::isfinite(it->second))
    throw InputError(run.filename() + ": a run with wall particles needs /parameters@" + name +
                     " (docs/walls.md)");
  return it->second;
}

// The mean of each component of /observables/<name> [3] over t0 <= t <= t1, with its
// blocking error; NaN (and no samples) where the run has no such series.
VectorMean window_mean(const RunReader& run, const std::string& name, double scale, double t0,
                       double t1, std::size_t& samples) {
  VectorMean m;
  samples = 0;
  const auto root = run.file().root();
  if (!root.exists("observables") || !root.open_group("observables").exists(name)) return m;
  const auto ts = h5::TimeSeries::open(root.open_group("observables"), name);
  const hsize_t n = std::min(ts.time().rows(), ts.value().rows());
  const auto t = ts.time().read_rows<double>(0, n);
  const auto v = ts.value().read_rows<double>(0, n);
  if (n == 0 || v.size() != 3 * n)
    throw InputError(run.filename() + ": /observables/" + name + " is not a [3] series");
  BlockingAccumulator acc(3);
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < t0 || t[i] > t1) continue;
    const double x[3] = {scale * v[3 * i], scale * v[3 * i + 1], scale * v[3 * i + 2]};
    acc.push(x);
  }
  samples = acc.count();
  if (samples == 0) return m;
  for (std::size_t c = 0; c < 3; ++c) {
    m.value[c] = acc.mean(c);
    m.error[c] = samples > 1 ? acc.error(c).error : std::nan("");
  }
  return m;
}

void write_mean(const h5::Group& g, const std::string& name, const VectorMean& m) {
  g.write(name, m.value.data(), {3});
  g.write(name + "_err", m.error.data(), {3});
}

VectorMean read_mean(const h5::Group& g, const std::string& name, const std::string& file) {
  VectorMean m;
  const auto v = g.open_dataset(name).read_all<double>();
  const auto e = g.open_dataset(name + "_err").read_all<double>();
  if (v.size() != 3 || e.size() != 3)
    throw InputError(file + ": /walls/" + name + " must hold 3 values (x, y, z)");
  std::copy(v.begin(), v.end(), m.value.begin());
  std::copy(e.begin(), e.end(), m.error.begin());
  return m;
}

struct SplineDeleter {
  void operator()(gsl_spline* s) const { gsl_spline_free(s); }
};

// The engine's TabulatedWallFlow: a natural cubic spline through the samples at equally
// spaced knots from the bottom to the top wall plane.
double tabulated_ux(const WallRecord& w, double y) {
  const std::size_t n = w.flow_samples.size();
  if (n < 3)
    throw InputError("tabulated wall flow: " + std::to_string(n) +
                     " samples of U_x; needs >= 3 (the two walls and the gap)");
  std::vector<double> knots(n);
  for (std::size_t k = 0; k < n; ++k)
    knots[k] =
        w.y_bottom + (w.y_top - w.y_bottom) * static_cast<double>(k) / static_cast<double>(n - 1);
  knots.back() = w.y_top;
  gsl_set_error_handler_off();
  std::unique_ptr<gsl_spline, SplineDeleter> s(gsl_spline_alloc(gsl_interp_cspline, n));
  if (!s || gsl_spline_init(s.get(), knots.data(), w.flow_samples.data(), n) != GSL_SUCCESS)
    throw InputError("tabulated wall flow: cannot build the cubic spline of its samples");
  return gsl_spline_eval(s.get(), std::clamp(y, w.y_bottom, w.y_top), nullptr);
}

}  // namespace

WallRecord wall_record_of_run(const RunReader& run, double t0, double t1) {
  WallRecord w;
  if (!run.has_walls()) return w;
  w.on = true;
  w.flow = run.parameters().string("walls", "");
  w.y_bottom = parameter(run, "y_bottom");
  w.y_top = parameter(run, "y_top");
  if (w.flow == "couette") {
    w.v_top = parameter(run, "wall_speed");
    w.v_bottom = -w.v_top;
  } else if (w.flow == "channel") {
    w.u_max = parameter(run, "u_max");
  } else if (w.flow == "tabulated") {
    const auto p = run.file().root().open_group("parameters");
    if (!p.exists("flow_samples"))
      throw InputError(run.filename() +
                       ": a tabulated flow between walls needs /parameters/flow_samples");
    w.flow_samples = p.open_dataset("flow_samples").read_all<double>();
    if (w.flow_samples.size() < 3)
      throw InputError(run.filename() + ": /parameters/flow_samples holds fewer than 3 samples");
    w.v_bottom = w.flow_samples.front();
    w.v_top = w.flow_samples.back();
  } else {
    throw InputError(run.filename() + ": /parameters@walls = '" + w.flow +
                     "' is not couette, channel or tabulated");
  }
  const auto& box = run.box();
  const double per_area = 1 / (box[0] * box[2]);
  std::size_t nb = 0, nt = 0, nd = 0;
  // the wall stresses are already per area; the drag is a force
  w.bottom = window_mean(run, "wall_stress_bottom", 1.0, t0, t1, nb);
  w.top = window_mean(run, "wall_stress_top", 1.0, t0, t1, nt);
  w.drag = window_mean(run, "drag_force", per_area, t0, t1, nd);
  w.n_samples = std::min({nb, nt, nd});
  return w;
}

double wall_flow_ux(const WallRecord& w, double y) {
  const double s = std::clamp((y - w.y_bottom) / (w.y_top - w.y_bottom), 0.0, 1.0);
  if (w.flow == "couette") return w.v_bottom + (w.v_top - w.v_bottom) * s;
  if (w.flow == "channel") return 4 * w.u_max * s * (1 - s);
  if (w.flow == "tabulated") return tabulated_ux(w, y);
  throw InputError("wall flow '" + w.flow + "' is not couette, channel or tabulated");
}

void write_wall_record(const h5::Group& root, const WallRecord& w) {
  if (!w.on) return;
  const auto g = root.create_group("walls");
  g.set_attr("flow", w.flow);
  g.set_attr("y_bottom", w.y_bottom);
  g.set_attr("y_top", w.y_top);
  g.set_attr("v_bottom", w.v_bottom);
  g.set_attr("v_top", w.v_top);
  g.set_attr("u_max", w.u_max);
  g.set_attr("n_samples", static_cast<std::int64_t>(w.n_samples));
  if (!w.flow_samples.empty())
    g.write("flow_samples", w.flow_samples.data(), {w.flow_samples.size()});
  write_mean(g, "stress_bottom", w.bottom);
  write_mean(g, "stress_top", w.top);
  write_mean(g, "drag_per_area", w.drag);
}

WallRecord read_wall_record(const h5::Group& root, const std::string& filename) {
  WallRecord w;
  if (!root.exists("walls")) return w;
  const auto g = root.open_group("walls");
  w.on = true;
  w.flow = g.attr_string("flow");
  w.y_bottom = g.attr_double("y_bottom");
  w.y_top = g.attr_double("y_top");
  w.v_bottom = g.attr_double("v_bottom");
  w.v_top = g.attr_double("v_top");
  w.u_max = g.attr_double("u_max");
  w.n_samples = static_cast<std::size_t>(g.attr_int("n_samples"));
  if (g.exists("flow_samples")) w.flow_samples = g.open_dataset("flow_samples").read_all<double>();
  if (!(w.y_top > w.y_bottom))
    throw InputError(filename + ": /walls@y_top must lie above /walls@y_bottom");
  w.bottom = read_mean(g, "stress_bottom", filename);
  w.top = read_mean(g, "stress_top", filename);
  w.drag = read_mean(g, "drag_per_area", filename);
  return w;
}

}  // namespace densus::analysis
