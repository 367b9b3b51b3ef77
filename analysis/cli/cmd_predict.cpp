// `densus-analyze predict`: profiles phi, J, mu, Theta_s, P from the imposed flow (SPEC §8).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

#include "error.hpp"
#include "predict.hpp"
#include "profile_io.hpp"
#include "results_io.hpp"
#include "text_io.hpp"

namespace {
struct PredictArgs {
  std::string relations, output = "prediction", weights = "paper", closure = "auto";
  std::string measured, table, phi = "centre";
  double kappa = std::nan(""), ly = std::nan(""), phi_bar = std::nan(""), drag_length = 1.0;
  double blend = 0.005;
  std::size_t nbins = 0;
};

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

void run_predict(const PredictArgs& a) {
  using namespace densus::analysis;
  const auto col = read_collapse_h5(a.relations);
  const System sys = col.system == "rods" ? System::rods : System::spheres;
  const auto& laws = a.weights == "optimum" ? col.laws_optimum : col.laws_paper;
  const ClosureMode mode = a.closure == "f1a"   ? ClosureMode::f1a
                           : a.closure == "f1b" ? ClosureMode::f1b
                                                : ClosureMode::automatic;
  const Closure cl(laws, sys, mode, col.phi_JH, a.blend);

  PredictionOutput out;
  out.relations_source = a.relations;
  out.weights = a.weights;
  out.closure = a.closure;
  PredictInput in;
  in.drag_length = a.drag_length;
  double ly = a.ly, kappa = a.kappa, phi_bar = a.phi_bar;
  std::size_t nb = a.nbins;
  ProfileResult meas;
  ProfileRunInfo minfo;
  if (!a.measured.empty()) {
    read_profiles_h5(a.measured, meas, minfo);
    if (minfo.homogeneous)
      throw InputError("--measured " + a.measured +
                       " is a homogeneous run; predict needs an "
                       "inhomogeneous profile");
    if (!std::isfinite(ly)) ly = meas.geometry.ly;
    if (nb == 0) nb = meas.geometry.nbins;
    if (!std::isfinite(kappa) && minfo.flow == "sinusoidal") kappa = minfo.kappa;
    if (!std::isfinite(phi_bar)) phi_bar = meas.box.phi;
    in.eta = meas.eta;
    in.a = meas.a;
  }
  if (nb == 0) nb = 100;
  if (!std::isfinite(phi_bar))
    throw InputError("--phi-bar is required (or --measured to take it from a profile)");
  require(nb >= 4 && nb <= 100000, "--nbins", static_cast<double>(nb), "4 <= nbins <= 100000");
  in.phi_bar = phi_bar;
  const auto centre = [&](std::size_t l) {
    return (static_cast<double>(l) + 0.5) * ly / static_cast<double>(nb);
  };
  if (!a.table.empty()) {
    const auto t = read_csv(a.table);
    const int cy = t.column("y"), cu = t.column("U");
    if (cy < 0 || cu < 0) throw InputError(a.table + ": needs columns y and U");
    std::vector<double> ty, tu;
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      ty.push_back(t.number(r, cy));
      tu.push_back(t.number(r, cu));
    }
    if (ty.size() < 4) throw InputError(a.table + ": needs at least 4 rows");
    for (std::size_t k = 1; k < ty.size(); ++k)
      if (!(ty[k] > ty[k - 1])) throw InputError(a.table + ": y must increase strictly");
    if (!std::isfinite(ly)) throw InputError("--Ly is required with --table (period of U)");
    for (std::size_t l = 0; l < nb; ++l) {
      in.U.push_back(periodic_interp(ty, tu, ly, centre(l)));
      in.U_face.push_back(
          periodic_interp(ty, tu, ly, (static_cast<double>(l) + 1) * ly / static_cast<double>(nb)));
    }
    out.flow = "tabulated";
  } else {
    if (!std::isfinite(kappa) || !std::isfinite(ly))
      throw InputError(
          "sinusoidal flow needs --kappa and --Ly (or --measured from a "
          "sinusoidal run), or give --table");
    require(kappa != 0, "--kappa", kappa, "non-zero");
    require(ly > 0, "--Ly", ly, "> 0");
    const double k2 = 2 * std::numbers::pi / ly;
    for (std::size_t l = 0; l < nb; ++l) {
      in.U.push_back(kappa * std::sin(k2 * centre(l)));
      in.U_face.push_back(
          kappa * std::sin(k2 * (static_cast<double>(l) + 1) * ly / static_cast<double>(nb)));
      const double c = std::cos(k2 * centre(l)) * kappa;
      in.sign.push_back(c > 0 ? 1.0 : (c < 0 ? -1.0 : 0.0));
    }
    out.flow = "sinusoidal";
  }
  in.ly = ly;
  out.phi_bar = phi_bar;
  out.kappa = kappa;
  out.result = predict_profiles(in, cl);
  if (!a.measured.empty()) {
    if (meas.geometry.nbins != nb)
      throw InputError("--measured has " + std::to_string(meas.geometry.nbins) +
                       " bins, the prediction " + std::to_string(nb) + "; leave --nbins out");
    out.has_measured = true;
    out.measured_source = a.measured;
    out.measured_P = meas.box.P;
    const Column& phi = a.phi == "overlap" ? meas.phi_overlap : meas.phi;
    out.m_y = meas.y;
    out.m_phi = phi.value;
    out.m_phi_err = phi.error;
    out.m_J = meas.J.value;
    out.m_J_err = meas.J.error;
    out.m_mu = meas.mu.value;
    for (double& m : out.m_mu) m = std::abs(m);
    out.m_mu_err = meas.mu.error;
    out.m_theta = meas.theta.value;
    out.m_theta_err = meas.theta.error;
    out.rms_phi = rms_relative_error(out.result.phi, out.m_phi);
    out.rms_J = rms_relative_error(out.result.J, out.m_J);
    out.rms_mu = rms_relative_error(out.result.mu, out.m_mu);
    out.rms_theta = rms_relative_error(out.result.theta, out.m_theta);
  }
  write_prediction_h5(a.output + ".h5", out);
  const auto& r = out.result;
  write_csv(a.output + ".csv", {"y", "U", "phi", "J", "mu", "Theta_s"},
            {r.y, r.U, r.phi, r.J, r.mu, r.theta});
  const auto text = prediction_text(out);
  write_text(a.output + ".txt", text);
  std::cout << text << "wrote " << a.output << ".{h5,csv,txt}\n";
}
}  // namespace

void setup_predict(CLI::App& app) {
  auto args = std::make_shared<PredictArgs>();
  auto* sub = app.add_subcommand(
      "predict",
      "Solve the momentum balance with the fitted scaling relations for phi(y), J, "
      "mu, Theta_s and P from the imposed U(y)");
  sub->add_option("--relations", args->relations, "collapse result (.h5) from `collapse`")
      ->required();
  sub->add_option("--weights", args->weights, "master curves with paper or optimum weights")
      ->check(CLI::IsMember({"paper", "optimum"}));
  sub->add_option("--closure", args->closure,
                  "auto (spheres: F1a below phi_J^H, F1b above, blended; rods: F1b), f1a, f1b")
      ->check(CLI::IsMember({"auto", "f1a", "f1b"}));
  sub->add_option("--kappa", args->kappa, "amplitude of U = kappa sin(2 pi y/Ly)");
  sub->add_option("--Ly", args->ly, "box height (period of U)");
  sub->add_option("--nbins", args->nbins, "number of bins (default: as --measured, else 100)");
  sub->add_option("--table", args->table, "tabulated periodic U: CSV with columns y,U");
  sub->add_option("--phi-bar", args->phi_bar, "mean volume fraction (default: from --measured)");
  sub->add_option("--measured", args->measured,
                  "inhomogeneous profile file to compare with (RMS relative errors)");
  sub->add_option("--phi", args->phi, "phi estimator of --measured: centre or overlap")
      ->check(CLI::IsMember({"centre", "overlap"}));
  sub->add_option("--drag-length", args->drag_length,
                  "l_d = <a^3>/<a> in units of a in the (2 l_d/(9 phi)) dmu/dy term (default 1 "
                  "as in the paper's Eq. 22; 1.56 for equal numbers of a and 1.4a)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--blend-width", args->blend,
                  "width in phi of the F1a/F1b blend at phi_J^H (auto closure, default 0.005)")
      ->check(CLI::PositiveNumber);
  sub->add_option("-o,--output", args->output, "output prefix (default: prediction)");
  sub->callback([args] { run_predict(*args); });
}
