// The wall-bounded steps of the prediction (pipeline_steps.hpp): where the walls are and how
// fast they move, the imposed flow across the gap, and the comparison with the measured
// profile with the near-wall bins kept apart.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "h5/h5.hpp"
#include "predict/pipeline_steps.hpp"
#include "predict/wall_gap.hpp"

namespace densus::analysis {

namespace {

// Flows of a wall-bounded run as its /parameters@flow names them.
bool wall_bounded_flow(const std::string& flow) {
  return flow == "couette" || flow == "channel" || flow == "tabulated_walls";
}

double number_attr(const h5::Group& g, const char* name, const std::string& file) {
  if (!g.has_attr(name))
    throw InputError(file + ": /parameters@" + name +
                     " missing (a wall-bounded run records it); give --walls Y0 Y1 "
                     "--wall-velocity VB VT and --wall-flow");
  return g.attr_double(name);
}

// The geometry the run records: wall planes, flow kind, wall speeds, phi of the gap.
void from_run_file(const std::string& run, WallReport& w, PredictionRun& r) {
  if (!std::filesystem::exists(run))
    throw InputError("the measured profile is of a wall-bounded run whose run file " + run +
                     " cannot be read: give --walls Y0 Y1 --wall-velocity VB VT and --wall-flow");
  h5::File f(run, h5::File::Mode::read);
  const auto g = f.root().open_group("parameters");
  w.source = run + " /parameters";
  w.flow = g.has_attr("walls") ? g.attr_string("walls") : "";
  w.y_bottom = number_attr(g, "y_bottom", run);
  w.y_top = number_attr(g, "y_top", run);
  if (w.flow == "couette") {
    const double V = number_attr(g, "wall_speed", run);
    w.v_bottom = -V;
    w.v_top = V;
  } else if (w.flow == "channel") {
    w.u_max = number_attr(g, "u_max", run);
  }
  if (!std::isfinite(r.phi_bar) && g.has_attr("phi_gap")) r.phi_bar = g.attr_double("phi_gap");
}

// The geometry a profile file records of its run's walls (profiles/wall_record.hpp): also in
// a seed average, whose source is no run file.
void from_profile(const WallRecord& rec, const std::string& file, WallReport& w, PredictionRun& r) {
  w.source = file + " /walls";
  w.flow = rec.flow;
  w.y_bottom = rec.y_bottom;
  w.y_top = rec.y_top;
  w.v_bottom = rec.v_bottom;
  w.v_top = rec.v_top;
  if (rec.flow == "channel") w.u_max = rec.u_max;
  if (!std::isfinite(r.phi_bar))
    r.phi_bar = r.meas.box.phi * r.meas.geometry.ly / (rec.y_top - rec.y_bottom);
}

// The runs behind the measured profile (one, or the seeds of an average) with their windows;
// the geometry from the first, which every other run must share.
void from_run_files(const ProfileRunInfo& m, WallReport& w, PredictionRun& r) {
  const bool average = !m.averaged_from.empty();
  w.run_files = average ? m.averaged_from : std::vector<std::string>{m.source};
  w.run_t_start = average ? m.averaged_t_start : std::vector<double>{m.t_start};
  w.run_t_end = average ? m.averaged_t_end : std::vector<double>{m.t_end};
  const bool phi_given = std::isfinite(r.phi_bar);
  from_run_file(w.run_files.front(), w, r);
  const WallReport first = w;
  double phi_sum = r.phi_bar;  // without --phi-bar: the mean of the runs' phi_gap
  for (std::size_t k = 1; k < w.run_files.size(); ++k) {
    WallReport other;
    if (!phi_given) r.phi_bar = std::nan("");
    from_run_file(w.run_files[k], other, r);
    phi_sum += r.phi_bar;
    const bool same =
        other.flow == first.flow && other.y_bottom == first.y_bottom &&
        other.y_top == first.y_top && other.v_bottom == first.v_bottom &&
        other.v_top == first.v_top &&
        (other.u_max == first.u_max || (std::isnan(other.u_max) && std::isnan(first.u_max)));
    if (!same)
      throw InputError("the measured profile averages runs of different walls: " + w.run_files[k] +
                       " and " + w.run_files.front() +
                       " differ in the wall planes, speeds or flow");
  }
  r.phi_bar = phi_given ? r.phi_bar : phi_sum / static_cast<double>(w.run_files.size());
  w.source =
      first.source +
      (average ? " (the first of " + std::to_string(w.run_files.size()) + " runs averaged)" : "");
}

// The mean of /observables/<name>[0] (the x component) over the samples with t0 <= t <= t1;
// NaN where the run file lacks the series or no sample lies in the window.
double mean_wall_stress(const std::string& run, const std::string& name, double t0, double t1) {
  if (run.empty() || !std::filesystem::exists(run)) return std::nan("");
  h5::File f(run, h5::File::Mode::read);
  const auto root = f.root();
  if (!root.exists("observables") || !root.open_group("observables").exists(name))
    return std::nan("");
  const auto ts = h5::TimeSeries::open(root.open_group("observables"), name);
  const hsize_t n = ts.samples();
  const auto t = ts.time().read_rows<double>(0, n);
  const auto v = ts.value().read_rows<double>(0, n);
  const std::size_t width = n ? v.size() / n : 0;
  double s = 0;
  std::size_t k = 0;
  for (std::size_t i = 0; i < t.size() && width > 0; ++i)
    if (t[i] >= t0 && t[i] <= t1) {
      s += v[i * width];
      ++k;
    }
  return k ? s / static_cast<double>(k) : std::nan("");
}

// The runs' wall shear stresses, each over its own window, averaged (NaN if any run has none).
double mean_over_runs(const WallReport& w, const std::string& name) {
  double s = 0;
  for (std::size_t k = 0; k < w.run_files.size(); ++k)
    s += mean_wall_stress(w.run_files[k], name, w.run_t_start.at(k), w.run_t_end.at(k));
  return w.run_files.empty() ? std::nan("") : s / static_cast<double>(w.run_files.size());
}

// Linear interpolation of v(x) at t, x ascending; the end values outside.
double interp(const std::vector<double>& x, const std::vector<double>& v, double t) {
  if (x.empty()) return std::nan("");
  if (t <= x.front()) return v.front();
  if (t >= x.back()) return v.back();
  const auto hi = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), t) - x.begin());
  const double s = (t - x[hi - 1]) / (x[hi] - x[hi - 1]);
  return v[hi - 1] + s * (v[hi] - v[hi - 1]);
}

std::vector<double> at_bins(const std::vector<double>& my, const std::vector<double>& v,
                            const std::vector<double>& y) {
  std::vector<double> out;
  for (double t : y) out.push_back(interp(my, v, t));
  return out;
}

// U(y) of the flow kind, s the position across the wall planes.
double imposed_U(const PredictOptions& o, const WallReport& w, const std::vector<double>& ty,
                 const std::vector<double>& tu, double y) {
  const double s = (y - w.y_bottom) / (w.y_top - w.y_bottom);
  if (!o.table.empty()) return interp(ty, tu, y);
  if (w.flow == "channel") return 4 * w.u_max * s * (1 - s);
  return w.v_bottom + (w.v_top - w.v_bottom) * s;
}

void read_table(const std::string& file, std::vector<double>& ty, std::vector<double>& tu) {
  const auto t = read_csv(file);
  const int cy = t.column("y"), cu = t.column("U");
  if (cy < 0 || cu < 0) throw InputError(file + ": needs columns y and U");
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    ty.push_back(t.number(k, cy));
    tu.push_back(t.number(k, cu));
    if (k > 0 && !(ty[k] > ty[k - 1])) throw InputError(file + ": y must increase strictly");
  }
  if (ty.size() < 2) throw InputError(file + ": needs at least 2 rows");
}

double rms_abs(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) {
      s += (a[i] - b[i]) * (a[i] - b[i]);
      ++n;
    }
  return n ? std::sqrt(s / static_cast<double>(n)) : std::nan("");
}

// v with the near-wall bins set to NaN (left out by the RMS errors).
std::vector<double> core_of(const std::vector<double>& v, const std::vector<double>& near) {
  std::vector<double> out = v;
  for (std::size_t l = 0; l < out.size() && l < near.size(); ++l)
    if (near[l] != 0) out[l] = std::nan("");
  return out;
}

}  // namespace

double gap_pressure(const ProfileResult& meas, const WallReport& w) {
  double sP = 0;
  std::size_t nP = 0;
  for (std::size_t k = 0; k < meas.y.size() && k < meas.P_local.value.size(); ++k) {
    const double t = meas.y[k], v = meas.P_local.value[k];
    if (t - w.y_bottom >= w.near_wall_width && w.y_top - t >= w.near_wall_width &&
        std::isfinite(v)) {
      sP += v;
      ++nP;
    }
  }
  return nP ? sP / static_cast<double>(nP) : meas.box.P;
}

bool wall_geometry(const PredictOptions& o, const ProfileRunInfo* measured, PredictionRun& r) {
  WallReport& w = r.out.walls;
  if (!o.walls.empty()) {
    w.y_bottom = o.walls.at(0);
    w.y_top = o.walls.at(1);
    w.source = "--walls";
    w.flow = !o.table.empty() ? "tabulated" : o.wall_flow;
    if (w.flow.empty())
      throw InputError("--walls needs --wall-flow couette|channel (or --table U.csv)");
  } else if (measured && r.meas.walls.on) {
    from_profile(r.meas.walls, o.measured, w, r);
    w.t_start = measured->t_start;
    w.t_end = measured->t_end;
    if (!o.table.empty() || r.meas.walls.flow == "tabulated") w.flow = "tabulated";
  } else if (measured && wall_bounded_flow(measured->flow)) {
    from_run_files(*measured, w, r);
    w.t_start = measured->t_start;
    w.t_end = measured->t_end;
    if (!o.table.empty() || measured->flow == "tabulated_walls") w.flow = "tabulated";
  } else {
    return false;
  }
  w.on = true;
  if (!o.wall_flow.empty() && o.table.empty()) w.flow = o.wall_flow;
  if (std::isfinite(o.u_max)) w.u_max = o.u_max;
  if (!o.wall_velocity.empty()) {
    w.v_bottom = o.wall_velocity.at(0);
    w.v_top = o.wall_velocity.at(1);
  } else if (w.flow == "couette" && w.source == "--walls") {
    throw InputError("--walls with --wall-flow couette needs --wall-velocity VB VT");
  }
  if (w.flow == "tabulated" && o.table.empty())
    throw InputError("a tabulated flow between walls needs --table U.csv (columns y, U)");
  if (w.flow == "channel") {
    require(std::isfinite(w.u_max) && w.u_max != 0, "--u-max (channel centre-line speed)", w.u_max,
            "finite and non-zero");
    if (o.wall_velocity.empty()) w.v_bottom = w.v_top = 0;
  }
  if (!std::isfinite(r.ly)) throw InputError("--walls needs --Ly (the box height) or --measured");
  require(w.y_top > w.y_bottom, "--walls Y1 (top wall plane)", w.y_top,
          "> Y0 = " + format_number(w.y_bottom) + " (the bottom wall plane)");
  require(o.no_slip_offset >= 0, "--no-slip-offset", o.no_slip_offset,
          ">= 0 (distance into the gap from each wall plane)");
  require(o.near_wall_width >= 0, "--near-wall-width", o.near_wall_width, ">= 0");
  w.no_slip_offset = o.no_slip_offset;
  w.slip_length = o.slip_length;
  w.near_wall_width = o.near_wall_width;
  return true;
}

// U at the bins' centres and faces and sgn(gammadot) per bin; false where a bin's centre lies
// on the channel's centre line (sign 0: the bin's net shear is zero, its J* 0 for any phi).
bool wall_bins(const PredictOptions& o, const WallReport& w, double y0, double y1,
               const std::vector<double>& ty, const std::vector<double>& tu, PredictionRun& r) {
  r.in.U.clear();
  r.in.U_face.clear();
  r.in.sign.clear();
  const double dy = (y1 - y0) / static_cast<double>(r.nb);
  bool centred = false;
  for (std::size_t l = 0; l < r.nb; ++l) {
    const double yc = y0 + (static_cast<double>(l) + 0.5) * dy;
    r.in.U.push_back(imposed_U(o, w, ty, tu, yc));
    // the last face is the top wall: the solver puts V_top there
    r.in.U_face.push_back(
        l + 1 < r.nb ? imposed_U(o, w, ty, tu, y0 + (static_cast<double>(l) + 1) * dy) : w.v_top);
    if (w.flow == "couette") r.in.sign.push_back(w.v_top > w.v_bottom ? 1.0 : -1.0);
    if (w.flow == "channel") {
      const double s = (yc - w.y_bottom) / (w.y_top - w.y_bottom);
      const bool on_centre = std::abs(s - 0.5) < 1e-9;
      centred = centred || on_centre;
      r.in.sign.push_back((on_centre ? 0.0 : (s < 0.5 ? 1.0 : -1.0)) * (w.u_max > 0 ? 1 : -1));
    }
  }
  return !centred;
}

void wall_flow(const PredictOptions& o, PredictionRun& r) {
  const WallReport& w = r.out.walls;
  const double y0 = w.y_bottom + w.no_slip_offset, y1 = w.y_top - w.no_slip_offset;
  require(y1 > y0, "--no-slip-offset", w.no_slip_offset,
          "< half the gap between the wall planes, " + format_number(w.y_bottom) + " and " +
              format_number(w.y_top));
  std::vector<double> ty, tu;
  if (!o.table.empty()) read_table(o.table, ty, tu);
  // A bin centred on the channel's centre line has no net shear (sign 0): its J* is zero for
  // any phi, so the local closure puts it at the jamming point, the edge of the solver's phi
  // range, where the balance does not converge (or converges to a spurious state). An odd
  // default bin count is made even; an odd --nbins is refused.
  if (!wall_bins(o, w, y0, y1, ty, tu, r)) {
    if (o.nbins != 0)
      throw InputError("--nbins " + std::to_string(r.nb) +
                       " puts a bin's centre on the channel's centre line, where the shear rate "
                       "changes sign and the bin's J* is zero for any phi: give an even --nbins");
    r.nb += 1;
    wall_bins(o, w, y0, y1, ty, tu, r);
    r.out.notes.push_back(std::to_string(r.nb) + " bins across the gap: the default " +
                          std::to_string(r.nb - 1) +
                          " would centre a bin on the channel's centre line");
  }
  r.in.walls = {true,
                y0,
                y1,
                w.v_bottom,
                w.v_top,
                imposed_U(o, w, ty, tu, y0),
                imposed_U(o, w, ty, tu, y1),
                w.slip_length};
  r.in.ly = r.ly;
  check_wall_gap(r.in);  // before the closure is built: a bad gap is refused at once
  r.out.flow = w.flow;
}

void compare_with_measured_walls(const PredictOptions& o, PredictionRun& r) {
  auto& out = r.out;
  auto& w = out.walls;
  const auto& meas = r.meas;
  const auto& y = out.result.y;
  out.has_measured = true;
  out.measured_source = o.measured;
  out.notes.push_back("compared with the measured profile interpolated linearly at the " +
                      std::to_string(y.size()) + " bins across the gap");
  const Column& phi = o.phi == "overlap" ? meas.phi_overlap : meas.phi;
  std::vector<double> mu_abs = meas.mu.value;
  for (double& m : mu_abs) m = std::abs(m);
  out.m_y = y;
  out.m_phi = at_bins(meas.y, phi.value, y);
  out.m_phi_err = at_bins(meas.y, phi.error, y);
  out.m_J = at_bins(meas.y, meas.J.value, y);
  out.m_J_err = at_bins(meas.y, meas.J.error, y);
  out.m_mu = at_bins(meas.y, mu_abs, y);
  out.m_mu_err = at_bins(meas.y, meas.mu.error, y);
  out.m_theta = at_bins(meas.y, meas.theta.value, y);
  out.m_theta_err = at_bins(meas.y, meas.theta.error, y);
  w.m_u = at_bins(meas.y, meas.ux.value, y);
  w.m_u_err = at_bins(meas.y, meas.ux.error, y);
  w.near_wall.clear();
  w.n_core = 0;
  for (double t : y) {
    const bool near = t - w.y_bottom < w.near_wall_width || w.y_top - t < w.near_wall_width;
    w.near_wall.push_back(near ? 1.0 : 0.0);
    if (!near) ++w.n_core;
  }
  const auto& p = out.result;
  out.rms_phi = rms_relative_error(p.phi, out.m_phi);
  out.rms_abs_phi = rms_abs(p.phi, out.m_phi);
  out.rms_J = rms_relative_error(p.J, out.m_J);
  out.rms_mu = rms_relative_error(p.mu, out.m_mu);
  out.rms_theta = rms_relative_error(p.theta, out.m_theta);
  w.rms_abs_u_all = rms_abs(p.u, w.m_u);
  const auto& nw = w.near_wall;
  w.rms_phi = rms_relative_error(core_of(p.phi, nw), out.m_phi);
  w.rms_abs_phi = rms_abs(core_of(p.phi, nw), out.m_phi);
  w.rms_J = rms_relative_error(core_of(p.J, nw), out.m_J);
  w.rms_mu = rms_relative_error(core_of(p.mu, nw), out.m_mu);
  w.rms_theta = rms_relative_error(core_of(p.theta, nw), out.m_theta);
  w.rms_abs_u = rms_abs(core_of(p.u, nw), w.m_u);
  out.measured_P = gap_pressure(meas, w);
  if (meas.walls.on) {  // recorded over the profile's window (of every run of an average)
    w.measured_tau_bottom = meas.walls.bottom.value[0];
    w.measured_tau_top = meas.walls.top.value[0];
    return;
  }
  w.measured_tau_bottom = mean_over_runs(w, "wall_stress_bottom");
  w.measured_tau_top = mean_over_runs(w, "wall_stress_top");
}

}  // namespace densus::analysis
