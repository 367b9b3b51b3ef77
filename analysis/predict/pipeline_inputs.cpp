#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "predict/pipeline_steps.hpp"
#include "profiles/profile_io.hpp"

namespace densus::analysis {

namespace {

// The measured profile on bins k times as wide: means of k neighbours, errors combined as for
// a mean of independent values.
std::vector<double> coarsen(const std::vector<double>& v, std::size_t k, bool error = false) {
  std::vector<double> out;
  for (std::size_t i = 0; i + k <= v.size(); i += k) {
    double s = 0;
    for (std::size_t j = i; j < i + k; ++j) s += error ? v[j] * v[j] : v[j];
    out.push_back(error ? std::sqrt(s) / static_cast<double>(k) : s / static_cast<double>(k));
  }
  return out;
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

double periodic_interp(const std::vector<double>& y, const std::vector<double>& U, double ly,
                       double x) {
  // y sorted ascending within [0, ly)
  const std::size_t n = y.size();
  x = std::fmod(x, ly);
  if (x < 0) x += ly;
  std::size_t k = 0;
  while (k < n && y[k] <= x) ++k;
  const std::size_t hi = k % n, lo = (k + n - 1) % n;
  double ylo = y[lo], yhi = y[hi];
  if (k == 0) ylo -= ly;
  if (k == n) yhi += ly;
  const double t = yhi > ylo ? (x - ylo) / (yhi - ylo) : 0.0;
  return U[lo] + t * (U[hi] - U[lo]);
}

// --measured: its geometry, eta, a and phi_bar stand in for the options not given.
void read_measured(const PredictOptions& o, PredictionRun& r) {
  ProfileRunInfo minfo;
  read_profiles_h5(o.measured, r.meas, minfo);
  if (minfo.homogeneous)
    throw InputError("--measured " + o.measured +
                     " is a homogeneous run; predict needs an "
                     "inhomogeneous profile");
  if (!std::isfinite(r.ly)) r.ly = r.meas.geometry.ly;
  if (wall_geometry(o, &minfo, r)) {
    // the bins across the gap as wide as the measured ones (the comparison interpolates)
    const double gap = r.out.walls.y_top - r.out.walls.y_bottom - 2 * o.no_slip_offset;
    if (r.nb == 0)
      r.nb = static_cast<std::size_t>(std::max(1.0, std::round(gap / r.meas.geometry.width())));
    if (!std::isfinite(r.phi_bar)) r.phi_bar = r.meas.box.phi;
    r.in.eta = r.meas.eta;
    r.in.a = r.meas.a;
    return;
  }
  if (r.nb == 0) r.nb = r.meas.geometry.nbins;
  if (r.meas.geometry.nbins % r.nb != 0)
    throw InputError("--nbins " + std::to_string(r.nb) + " does not divide the " +
                     std::to_string(r.meas.geometry.nbins) + " bins of --measured " + o.measured +
                     " (the comparison averages the measured bins in groups)");
  if (!std::isfinite(r.kappa) && minfo.flow == "sinusoidal") r.kappa = minfo.kappa;
  if (!std::isfinite(r.phi_bar)) r.phi_bar = r.meas.box.phi;
  r.in.eta = r.meas.eta;
  r.in.a = r.meas.a;
}

// l_d: the option overrides; else the relations' (the IH runs' radii), else the measured
// profile's, else the paper's Eq. 22 (a single radius, l_d = 1)
void choose_drag_length(const PredictRelations& rel, const PredictOptions& o, PredictionRun& r) {
  if (std::isfinite(o.drag_length)) {
    r.in.drag_length = o.drag_length;
    r.out.drag_length_source = "--drag-length";
  } else if (std::isfinite(rel.drag_length)) {
    r.in.drag_length = rel.drag_length;
    r.out.drag_length_source = "from the relations " + o.relations + ": " + rel.drag_length_source;
  } else if (!o.measured.empty() && std::isfinite(r.meas.drag_length)) {
    r.in.drag_length = r.meas.drag_length;
    r.out.drag_length_source =
        "from the particles' radii of --measured " + o.measured + " (the relations record none)";
  } else {
    r.in.drag_length = 1;
    r.out.drag_length_source =
        "default of the paper's Eq. 22: neither the relations nor --measured record l_d";
    if (!r.quiet)
      std::cerr << "warning: l_d = 1 (" << r.out.drag_length_source
                << "); give --drag-length (1.56 for equal numbers of radii a and 1.4a)\n";
  }
  r.out.drag_length = r.in.drag_length;
}

double bin_centre(const PredictionRun& r, std::size_t l) {
  return (static_cast<double>(l) + 0.5) * r.ly / static_cast<double>(r.nb);
}

double bin_face(const PredictionRun& r, std::size_t l) {
  return (static_cast<double>(l) + 1) * r.ly / static_cast<double>(r.nb);
}

// --table: U(y) interpolated, periodic in Ly, at the bin centres and faces.
void tabulated_flow(const PredictOptions& o, PredictionRun& r) {
  const auto t = read_csv(o.table);
  const int cy = t.column("y"), cu = t.column("U");
  if (cy < 0 || cu < 0) throw InputError(o.table + ": needs columns y and U");
  std::vector<double> ty, tu;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    ty.push_back(t.number(k, cy));
    tu.push_back(t.number(k, cu));
  }
  if (ty.size() < 4) throw InputError(o.table + ": needs at least 4 rows");
  for (std::size_t k = 1; k < ty.size(); ++k)
    if (!(ty[k] > ty[k - 1])) throw InputError(o.table + ": y must increase strictly");
  if (!std::isfinite(r.ly)) throw InputError("--Ly is required with --table (period of U)");
  for (std::size_t l = 0; l < r.nb; ++l) {
    r.in.U.push_back(periodic_interp(ty, tu, r.ly, bin_centre(r, l)));
    r.in.U_face.push_back(periodic_interp(ty, tu, r.ly, bin_face(r, l)));
  }
  r.out.flow = "tabulated";
}

// U = kappa sin(2 pi y/Ly), with the sign of its shear rate per bin.
void sinusoidal_flow(PredictionRun& r) {
  if (!std::isfinite(r.kappa) || !std::isfinite(r.ly))
    throw InputError(
        "sinusoidal flow needs --kappa and --Ly (or --measured from a "
        "sinusoidal run), or give --table");
  require(r.kappa != 0, "--kappa", r.kappa, "non-zero");
  require(r.ly > 0, "--Ly", r.ly, "> 0");
  const double k2 = 2 * std::numbers::pi / r.ly;
  for (std::size_t l = 0; l < r.nb; ++l) {
    r.in.U.push_back(r.kappa * std::sin(k2 * bin_centre(r, l)));
    // the phase evaluated left to right, k2 (l + 1) Ly / nb: bin_face's grouping, (l + 1) Ly /
    // nb first, can differ in the last bit
    r.in.U_face.push_back(
        r.kappa * std::sin(k2 * (static_cast<double>(l) + 1) * r.ly / static_cast<double>(r.nb)));
    const double c = std::cos(k2 * bin_centre(r, l)) * r.kappa;
    r.in.sign.push_back(c > 0 ? 1.0 : (c < 0 ? -1.0 : 0.0));
  }
  r.out.flow = "sinusoidal";
}

}  // namespace

PredictionRun prepare_inputs(const PredictRelations& rel, const PredictOptions& o, bool quiet) {
  PredictionRun r;
  r.quiet = quiet;
  r.out.relations_source = o.relations;
  r.out.weights = o.weights;
  r.out.closure = o.closure;
  r.ly = o.ly;
  r.kappa = o.kappa;
  r.phi_bar = o.phi_bar;
  r.nb = o.nbins;
  if (!o.measured.empty())
    read_measured(o, r);
  else
    wall_geometry(o, nullptr, r);
  choose_drag_length(rel, o, r);
  if (r.nb == 0) r.nb = 100;
  if (!std::isfinite(r.phi_bar))
    throw InputError("--phi-bar is required (or --measured to take it from a profile)");
  require(r.nb >= 4 && r.nb <= 100000, "--nbins", static_cast<double>(r.nb),
          "4 <= nbins <= 100000");
  r.in.phi_bar = r.phi_bar;
  if (r.out.walls.on)
    wall_flow(o, r);
  else if (!o.table.empty())
    tabulated_flow(o, r);
  else
    sinusoidal_flow(r);
  r.in.ly = r.ly;
  r.in.xi = o.xi;
  if (o.xi > 0) r.out.xi_source = "--xi";
  r.out.phi_bar = r.phi_bar;
  r.out.kappa = r.kappa;
  return r;
}

void compare_with_measured(const PredictOptions& o, PredictionRun& r) {
  auto& out = r.out;
  const auto& meas = r.meas;
  out.has_measured = true;
  out.measured_source = o.measured;
  out.measured_P = meas.box.P;
  const std::size_t k = meas.geometry.nbins / r.nb;
  if (k > 1)
    out.notes.push_back("compared with the measured profile averaged over groups of " +
                        std::to_string(k) + " bins");
  const Column& phi = o.phi == "overlap" ? meas.phi_overlap : meas.phi;
  std::vector<double> mu_abs = meas.mu.value;
  for (double& m : mu_abs) m = std::abs(m);
  out.m_y = coarsen(meas.y, k);
  out.m_phi = coarsen(phi.value, k);
  out.m_phi_err = coarsen(phi.error, k, true);
  out.m_J = coarsen(meas.J.value, k);
  out.m_J_err = coarsen(meas.J.error, k, true);
  out.m_mu = coarsen(mu_abs, k);
  out.m_mu_err = coarsen(meas.mu.error, k, true);
  out.m_theta = coarsen(meas.theta.value, k);
  out.m_theta_err = coarsen(meas.theta.error, k, true);
  out.rms_phi = rms_relative_error(out.result.phi, out.m_phi);
  out.rms_abs_phi = rms_abs(out.result.phi, out.m_phi);
  out.rms_J = rms_relative_error(out.result.J, out.m_J);
  out.rms_mu = rms_relative_error(out.result.mu, out.m_mu);
  out.rms_theta = rms_relative_error(out.result.theta, out.m_theta);
}

}  // namespace densus::analysis
