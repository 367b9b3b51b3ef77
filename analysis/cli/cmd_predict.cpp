// `densus-analyze predict`: profiles phi, J, mu, Theta_s, P from the imposed flow (SPEC §8).
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "option_checks.hpp"
#include "output/collapse_results.hpp"
#include "output/prediction_results.hpp"
#include "predict/closure_calibration.hpp"
#include "predict/closure_check.hpp"
#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"
#include "predict_closure_options.hpp"
#include "profiles/profile_io.hpp"

namespace {
struct PredictArgs {
  std::string relations, output = "prediction", weights = "paper", closure = "auto";
  std::string measured, table, phi = "overlap", start = "uniform";
  double kappa = std::nan(""), ly = std::nan(""), phi_bar = std::nan(""),
         drag_length = std::nan("");
  double blend = 0.005;
  std::size_t nbins = 0, bands = 40;
  bool allow_unconstrained = false;
  std::string calibrate = "yes", closure_table;
  std::string calibration_weights =
      densus::analysis::calibration_weighting_name(densus::analysis::kDefaultCalibrationWeighting);
  double phi_JIH = std::nan("");    // F1b's and F3's jamming point fixed (NaN: the collapse's)
  double xi = 0;                    // cooperativity length of the nonlocal Theta_s (0: local)
  std::vector<std::string> xi_fit;  // training IH profiles: xi fitted on them instead
  bool probe = false;  // only solve (no bands, no output, no warnings): see coarser_bins_note
};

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

std::string lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += "\n  " + l;
  return s;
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

// Returns the predicted P.
double run_predict(const PredictArgs& a) {
  using namespace densus::analysis;
  const auto col = read_collapse_h5(a.relations);
  const System sys = col.system == "rods" ? System::rods : System::spheres;
  // optimum: the optimised weights under the F1b closure's invertibility (what collapse puts
  // in laws_optimum); optimum-free: the relations' own optima, where the constraint moved them
  auto fitted = a.weights == "paper"                                      ? col.laws_paper
                : a.weights == "optimum" || col.laws_optimum_free.empty() ? col.laws_optimum
                                                                          : col.laws_optimum_free;
  const ClosureMode mode = a.closure == "f1a"   ? ClosureMode::f1a
                           : a.closure == "f1b" ? ClosureMode::f1b
                                                : ClosureMode::automatic;
  std::vector<std::string> notes;
  if (std::isfinite(a.phi_JIH)) {
    const std::size_t above = densus::cli::fix_jamming_point(fitted, a.phi_JIH, col.points);
    notes.push_back("phi_J^IH of F1b and F3 fixed at " + format_number(a.phi_JIH) +
                    " (--phi-JIH); " + std::to_string(above) +
                    " IH points at or above it, which the closure cannot reproduce");
  }
  const auto& cc = col.closure_constraint;
  if (a.weights == "optimum" && cc.checked && !cc.feasible) {
    if (!a.probe) std::cerr << "warning: collapse: " << cc.note << "\n";
    notes.push_back("collapse: " + cc.note);
  }
  // master curves the data do not constrain would make the closure an extrapolation: with
  // calibration the closure's own fit to the IH points pins them, and every solution is checked
  // against the data's ranges, so they are reported; only `--calibrate no` refuses them
  std::vector<std::string> bad;
  for (const auto& l : fitted) {
    const bool used = l.name == "F2" || l.name == "F3" ||
                      (l.name == "F1b" && mode != ClosureMode::f1a) ||
                      (l.name == "F1a_IH" && mode != ClosureMode::f1b);
    if (!used) continue;
    for (const auto& w : unconstrained_parameters(l, col.points, col.phi_JH)) bad.push_back(w);
  }
  if (!bad.empty()) {
    if (a.calibrate == "no" && !a.allow_unconstrained)
      throw InputError("predict: the " + a.weights +
                       " master curves have parameters the data do not constrain:" + lines(bad) +
                       "\n  add data there, fix the jamming point (collapse --phi-JIH), calibrate "
                       "the closure (--calibrate yes), or pass --allow-unconstrained");
    if (!a.probe)
      std::cerr << "warning: master-curve parameters the collapse does not constrain:" << lines(bad)
                << "\n";
    notes.push_back("collapse: " + std::to_string(bad.size()) +
                    " master-curve parameters not constrained by the data (see collapse.txt)");
  }

  PredictionOutput out;
  out.relations_source = a.relations;
  out.weights = a.weights;
  out.closure = a.closure;
  PredictInput in;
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
    if (meas.geometry.nbins % nb != 0)
      throw InputError("--nbins " + std::to_string(nb) + " does not divide the " +
                       std::to_string(meas.geometry.nbins) + " bins of --measured " + a.measured +
                       " (the comparison averages the measured bins in groups)");
    if (!std::isfinite(kappa) && minfo.flow == "sinusoidal") kappa = minfo.kappa;
    if (!std::isfinite(phi_bar)) phi_bar = meas.box.phi;
    in.eta = meas.eta;
    in.a = meas.a;
  }
  // l_d: the option overrides; else the relations' (the IH runs' radii), else the measured
  // profile's, else the paper's Eq. 22 (a single radius, l_d = 1)
  if (std::isfinite(a.drag_length)) {
    in.drag_length = a.drag_length;
    out.drag_length_source = "--drag-length";
  } else if (std::isfinite(col.drag_length)) {
    in.drag_length = col.drag_length;
    out.drag_length_source = "from the relations " + a.relations + ": " + col.drag_length_source;
  } else if (!a.measured.empty() && std::isfinite(meas.drag_length)) {
    in.drag_length = meas.drag_length;
    out.drag_length_source =
        "from the particles' radii of --measured " + a.measured + " (the relations record none)";
  } else {
    in.drag_length = 1;
    out.drag_length_source =
        "default of the paper's Eq. 22: neither the relations nor --measured record l_d";
    if (!a.probe)
      std::cerr << "warning: l_d = 1 (" << out.drag_length_source
                << "); give --drag-length (1.56 for equal numbers of radii a and 1.4a)\n";
  }
  out.drag_length = in.drag_length;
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
  in.xi = a.xi;
  if (a.xi > 0) out.xi_source = "--xi";
  out.phi_bar = phi_bar;
  out.kappa = kappa;
  // The closure from the collapse fits as they are, or calibrated on the IH points; solved,
  // then checked against the data.
  struct Attempt {
    std::vector<LawFit> laws;
    CalibrationResult cal;
    bool calibrated = false;
    PredictResult result;
    std::vector<std::string> notes;
    std::string start;
    double cons = 0;
    std::size_t n_cons = 0;
    bool largest_root = false;
    ClosureMode mode = ClosureMode::automatic;
    ClosureScatter scatter;
    std::vector<IntervalCheck> check;
  };
  auto solve_with = [&](bool calibrated, ClosureMode cmode) {
    Attempt at;
    at.calibrated = calibrated;
    at.mode = cmode;
    auto& an = at.notes;
    at.laws = fitted;
    if (calibrated) {
      at.cal = calibrate_closure(fitted, col.points, sys, cmode, col.phi_JH, a.blend,
                                 parse_calibration_weighting(a.calibration_weights));
      const auto& cal = at.cal;
      at.laws = cal.laws;
      an.push_back("closure calibrated on " + std::to_string(cal.after.n) + " IH points (" +
                   a.calibration_weights + " weights, " + std::to_string(cal.n_parameters) +
                   " parameters, " + std::to_string(cal.iterations) + " iterations, " +
                   cal.message + "): RMS ln(closure/data) J " + format_number(cal.before.rms_lnJ) +
                   " -> " + format_number(cal.after.rms_lnJ) + ", mu " +
                   format_number(cal.before.rms_lnmu) + " -> " + format_number(cal.after.rms_lnmu) +
                   ", Theta_s " + format_number(cal.before.rms_lntheta) + " -> " +
                   format_number(cal.after.rms_lntheta));
    } else {
      an.push_back("closure from the collapse's master curves as fitted (not calibrated)");
    }
    Closure cl(at.laws, sys, cmode, col.phi_JH, a.blend);
    if (calibrated)
      cl.set_largest_root(at.cal.largest_root);
    else
      choose_root_rule(cl, col.points);
    at.largest_root = cl.largest_root();
    at.cons = closure_lnJ_rms(cl, col.points, &at.n_cons);
    at.check = closure_interval_check(cl, col.points, col.phi_JH);
    at.start = a.start;
    cl.restrict_to_data(data_range(col.points).phi_lo, in.phi_bar);
    if (!a.xi_fit.empty()) {
      const auto fit = densus::cli::fit_xi(cl, a.xi_fit, a.phi == "overlap");
      in.xi = fit.xi;
      out.xi_source = densus::cli::xi_fit_note(fit, a.xi_fit.size());
    }
    at.scatter = closure_scatter(cl, col.points);
    {  // how far the closure misses its own IH data: the scatter the prediction inherits
      const auto cf = closure_fit(cl, col.points);
      std::string miss;
      auto chk = [&](const char* q, const char* rel, double r) {
        if (r > std::log(kRangeSlack))
          miss += std::string(miss.empty() ? "" : ", ") + q + " (" + rel +
                  ") by a typical factor " + format_number(std::exp(r));
      };
      chk("J", a.closure == "f1a" ? "F1a_IH/F2" : "F1b/F2", cf.rms_lnJ);
      chk("mu", "F2/F3", cf.rms_lnmu);
      chk("Theta_s", a.closure == "f1a" ? "F3" : "F1b", cf.rms_lntheta);
      if (!miss.empty()) {
        // what no function of phi can do better: the points' own scatter at given phi
        const auto fl = phi_function_floor(col.points);
        const std::string w =
            "warning: the " + a.closure + " closure misses the " + std::to_string(cf.n) +
            " IH points it was built from: " + miss +
            "; no closure can do much better: at given phi (bins of 0.01) the points "
            "themselves scatter by a typical factor " +
            format_number(std::exp(fl.rms_lnJ)) + " in J, " +
            format_number(std::exp(fl.rms_lntheta)) + " in Theta_s, " +
            format_number(std::exp(fl.rms_lnmu)) +
            " in mu (J at given phi differs between runs: the scaling relations do not "
            "collapse these data; expect errors of that size)";
        if (!a.probe) std::cerr << w << "\n";
        an.push_back(w);
      }
    }
    if (!a.closure_table.empty()) {  // the closure's J, mu, Theta_s(phi) on the solver's range
      std::vector<double> ph, J, mu, th;
      for (int k = 0; k <= 200; ++k) {
        const double x = cl.phi_min() + (cl.phi_max() - cl.phi_min()) * k / 200.0;
        double j, m, t;
        if (!cl.eval(x, j, m, t)) j = m = t = std::nan("");
        ph.push_back(x);
        J.push_back(j);
        mu.push_back(m);
        th.push_back(t);
      }
      write_csv(a.closure_table, {"phi", "J", "mu", "Theta_s"}, {ph, J, mu, th});
    }
    auto from_lorentzian = [&] {  // the paper's guess, refined by LM, then the full solve
      auto lin = in;
      const auto lz = lorentzian_fit(lin, cl);
      an.push_back(
          "Lorentzian bumps alone (the paper's method, LM on the balance): max |residual| " +
          format_number(lz.residual) + " after " + std::to_string(lz.iterations) +
          " iterations; then the full solve from them");
      lin.phi_start = lz.phi;
      lin.P_start = lz.P;
      lin.c_start = lz.c;
      return predict_profiles(lin, cl);
    };
    if (a.start == "lorentzian") {
      at.result = from_lorentzian();
    } else {
      // uniform start (direct, then continuation); where that fails, the paper's Lorentzian
      // guess, which reached the solution on the reduced-scale spheres at mu_p 0.5 (phi_bar 0.56)
      // where the continuation stalled
      try {
        at.result = predict_profiles(in, cl);
      } catch (const InputError& e) {
        const std::string first = e.what();
        if (first.find("did not converge") == std::string::npos) throw;
        try {
          at.result = from_lorentzian();
        } catch (const InputError&) {
          throw InputError(first + " (the Lorentzian start did not converge either)");
        }
        at.start = "lorentzian (the uniform start did not converge)";
        an.push_back("the uniform start did not converge; solved from the Lorentzian guess");
      }
    }
    {  // a solution that leaves the data behind the relations is refused, not returned
      const auto viol = physical_violations(at.result, data_range(col.points), cl.phi_max(),
                                            a.measured.empty() ? std::nan("") : meas.box.P);
      if (!viol.empty())
        throw InputError("predict: the solution of the momentum balance is not physical:" +
                         lines(viol) + "\n  (closure " + a.closure + ", " + a.weights +
                         " weights; try another --closure or --weights, or add data where the "
                         "relations extrapolate)");
    }
    return at;
  };
  const bool calibrated = a.calibrate == "yes";
  Attempt at;
  try {
    at = solve_with(calibrated, mode);
  } catch (const InputError& e) {
    // auto for spheres: where F1a's J at the hand-over lies below F1b's, the blended J(phi) has
    // a maximum near phi_J^H and the balance cannot be solved (reduced-scale spheres at mu_p 0.5,
    // phi_bar 0.60 > phi_J^H = 0.593: "the closure cannot carry the flow"); F1b alone, the
    // paper's relation above phi_J^H, is tried before giving up
    const std::string first = e.what();
    if (mode != ClosureMode::automatic || sys != System::spheres ||
        first.find("did not converge") == std::string::npos)
      throw;
    try {
      at = solve_with(calibrated, ClosureMode::f1b);
    } catch (const InputError&) {
      throw InputError(first + "\n  (the F1b closure alone did not converge either)");
    }
    at.notes.push_back("the auto closure did not converge (" + first.substr(0, 100) +
                       "...); solved with the F1b closure alone");
    out.closure = "f1b (auto did not converge)";
  }
  for (const auto& l : at.notes) notes.push_back(l);
  out.result = at.result;
  out.xi = in.xi;
  out.start = at.start;
  out.closure_rms_lnJ = at.cons;
  out.closure_n = at.n_cons;
  out.root_rule = at.largest_root ? "largest" : "smallest";
  if (a.probe) return out.result.P;
  in.phi_start.clear();
  out.notes = notes;
  // bands: draws from the calibration's covariance; uncalibrated, bootstrap refits of the
  // master curves
  out.bands = at.calibrated
                  ? prediction_bands_cov(at.cal, col.points, sys, at.mode, col.phi_JH, a.blend, in,
                                         out.result, a.bands, 4242, &at.scatter)
                  : prediction_bands(col.points, fitted, sys, at.mode, col.phi_JH, a.blend, in,
                                     out.result, a.bands, false);
  if (!a.measured.empty()) {
    out.has_measured = true;
    out.measured_source = a.measured;
    out.measured_P = meas.box.P;
    // on coarser bins (--nbins dividing the measured number) against the measured profile
    // averaged over groups of neighbouring bins
    const std::size_t k = meas.geometry.nbins / nb;
    if (k > 1)
      out.notes.push_back("compared with the measured profile averaged over groups of " +
                          std::to_string(k) + " bins");
    const Column& phi = a.phi == "overlap" ? meas.phi_overlap : meas.phi;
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
  out.closure_check = at.check;
  if (at.calibrated) out.calibration_weights = a.calibration_weights;
  if (at.calibrated) out.calibrated_laws = at.cal.laws;  // parameters with their errors
  write_prediction_h5(a.output + ".h5", out);
  const auto& r = out.result;
  const auto& bd = out.bands;
  if (bd.n_ok >= 2)
    write_csv(a.output + ".csv",
              {"y", "U", "phi", "J", "mu", "Theta_s", "phi_lo", "phi_hi", "J_lo", "J_hi", "mu_lo",
               "mu_hi", "Theta_s_lo", "Theta_s_hi"},
              {r.y, r.U, r.phi, r.J, r.mu, r.theta, bd.phi_lo, bd.phi_hi, bd.J_lo, bd.J_hi,
               bd.mu_lo, bd.mu_hi, bd.theta_lo, bd.theta_hi});
  else
    write_csv(a.output + ".csv", {"y", "U", "phi", "J", "mu", "Theta_s"},
              {r.y, r.U, r.phi, r.J, r.mu, r.theta});
  write_interval_check_csv(a.output + "_closure_check.csv", at.check);
  const auto text = prediction_text(out) + interval_check_text(at.check);
  write_text(a.output + ".txt", text);
  std::cout << text << "wrote " << a.output << ".{h5,csv,txt} and " << a.output
            << "_closure_check.csv\n";
  return out.result.P;
}

// Where the balance has no solution on the measured run's bins, whether it has one on bins
// twice as wide, said in the refusal (what the user can run instead). Measured on the held-out
// two-harmonic run (spheres mu_p 0.2, paper weights): on bins of a the continuation in the
// stress-gradient term stalls at lambda 0.88 with the bins beside the stagnation planes at the
// jamming end; on bins of 2a it converges; on a/2 it stalls at lambda 0.26. The discrete stress
// jump across a stagnation plane, (mu_l + mu_{l+1})/dy, grows as the bins narrow unless mu
// vanishes beside the plane, which this closure allows only at its jamming point.
std::string coarser_bins_note(const PredictArgs& a, const std::string& why) {
  if (a.probe || a.nbins != 0 || why.find("did not converge") == std::string::npos) return "";
  std::size_t nb = 100;
  if (!a.measured.empty()) {
    densus::analysis::ProfileResult m;
    densus::analysis::ProfileRunInfo info;
    densus::analysis::read_profiles_h5(a.measured, m, info);
    nb = m.geometry.nbins;
  }
  if (nb % 2 != 0 || nb / 2 < 8) return "";
  PredictArgs c = a;
  c.nbins = nb / 2;
  c.bands = 0;
  c.probe = true;
  try {
    const double P = run_predict(c);
    return "\n  on bins twice as wide the balance has a solution (P = " +
           densus::analysis::format_number(P) + "): --nbins " + std::to_string(nb / 2) +
           (a.measured.empty() ? "" : ", compared with the measured profile averaged in pairs");
  } catch (const densus::analysis::InputError&) {
    return "\n  (on bins twice as wide it has none either)";
  }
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
  sub->add_option("--weights", args->weights,
                  "master curves with the paper's weights, the optimised ones (optimum: kept where "
                  "the F1b closure is invertible, see collapse.txt) or the relations' own optima "
                  "(optimum-free)")
      ->check(CLI::IsMember({"paper", "optimum", "optimum-free"}));
  sub->add_option("--closure", args->closure,
                  "auto (spheres: F1a below phi_J^H, F1b above, blended; rods: F1b), f1a, f1b")
      ->check(CLI::IsMember({"auto", "f1a", "f1b"}));
  using densus::cli::integer_in;
  using densus::cli::number_in;
  sub->add_option("--kappa", args->kappa, "amplitude of U = kappa sin(2 pi y/Ly)")
      ->check(number_in(0, 1e6, true, false, "0 < kappa <= 1e6"));
  sub->add_option("--Ly", args->ly, "box height (period of U)")
      ->check(number_in(0, 1e6, true, false, "0 < Ly <= 1e6 (units of a)"));
  sub->add_option("--nbins", args->nbins, "number of bins (default: as --measured, else 100)")
      ->check(integer_in(4, 100000));
  sub->add_option("--table", args->table, "tabulated periodic U: CSV with columns y,U");
  sub->add_option("--phi-bar", args->phi_bar, "mean volume fraction (default: from --measured)")
      ->check(number_in(0, 0.74, true, true, "0 < phi_bar < 0.74"));
  sub->add_option("--measured", args->measured,
                  "inhomogeneous profile file to compare with (RMS relative errors)");
  sub->add_option("--phi", args->phi,
                  "phi estimator of --measured: overlap (default, as collapse) or centre")
      ->check(CLI::IsMember({"centre", "overlap"}));
  sub->add_option("--drag-length", args->drag_length,
                  "l_d of the (2 l_d/(9 phi)) dmu/dy term, in units of a (spheres <a^3>/(a^2 <a>): "
                  "1.56 for equal numbers of a and 1.4a; default: the relations' l_d from the "
                  "IH runs' radii, else --measured's, else 1 as in the paper's Eq. 22)")
      ->check(number_in(0, 100, true, false, "0 < l_d <= 100 (units of a)"));
  sub->add_option("--blend-width", args->blend,
                  "width in phi of the F1a/F1b blend at phi_J^H (auto closure, default 0.005)")
      ->check(number_in(0, 0.1, true, false, "0 < blend width <= 0.1 (in phi)"));
  sub->add_option("--start", args->start,
                  "solver start: uniform phi_bar (default) or lorentzian (the paper's bumps at "
                  "the stagnation points of U, fitted first)")
      ->check(CLI::IsMember({"uniform", "lorentzian"}));
  sub->add_option("--bands", args->bands,
                  "draws for the 68 % bands (default 40; 0: none): from the calibrated closure's "
                  "parameter covariance, or bootstrap refits with --calibrate no")
      ->check(integer_in(0, 100000));
  sub->add_option("--calibrate", args->calibrate,
                  "refit the closure's master curves together on the IH points, the collapse "
                  "fits as priors (default yes; no: the collapse fits as they are)")
      ->check(CLI::IsMember({"yes", "no"}));
  sub->add_option("--calibration-weights", args->calibration_weights,
                  "how the calibration weighs the points: with-homogeneous (default: IH bins "
                  "and homogeneous points, each set the same total weight), bins (each IH bin "
                  "1), phi-intervals (each phi interval of 0.02 the same weight), errors (each "
                  "residual its inverse log variance)")
      ->check(CLI::IsMember(densus::analysis::calibration_weighting_names()));
  sub->add_option("--closure-table", args->closure_table,
                  "also write the closure J, mu, Theta_s(phi) on the solver's phi range (CSV)");
  sub->add_option("--phi-JIH", args->phi_JIH,
                  "fix phi_J^IH of F1b and F3 at this value in the closure and its calibration "
                  "(default: the collapse's, kept above the densest IH bin by the calibration)")
      ->check(number_in(0.5, 0.74, false, true, "0.5 <= phi_J^IH < 0.74"));
  sub->add_option("--xi", args->xi,
                  "cooperativity length of the nonlocal Theta_s closure, Theta_s - xi^2 "
                  "Theta_s'' = Theta_s^local (units of a; default 0: the paper's local closure)")
      ->check(number_in(0, 1e6, false, false, "0 <= xi <= 1e6 (units of a; at most Ly)"));
  sub->add_option("--xi-fit", args->xi_fit,
                  "fit xi on these inhomogeneous profiles (the training runs) instead of --xi")
      ->excludes("--xi");
  sub->add_flag("--allow-unconstrained", args->allow_unconstrained,
                "predict even when master-curve parameters are not constrained by the data");
  sub->add_option("-o,--output", args->output, "output prefix (default: prediction)");
  sub->callback([args] {
    try {
      run_predict(*args);
    } catch (const densus::analysis::InputError& e) {
      throw densus::analysis::InputError(e.what() + coarser_bins_note(*args, e.what()));
    }
  });
}
