#include "predict/pipeline.hpp"

#include <cmath>
#include <iostream>

#include "core/error.hpp"
#include "core/text_io.hpp"
#include "predict/closure_calibration.hpp"
#include "predict/closure_check.hpp"
#include "predict/closure_options.hpp"
#include "predict/pipeline_steps.hpp"
#include "predict/predict.hpp"
#include "predict/predict_bands.hpp"

namespace densus::analysis {

std::string indented_lines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& l : v) s += "\n  " + l;
  return s;
}

namespace {

// The closure of one try (as fitted or calibrated, in one mode) and its solution.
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

// The closure's master curves: the collapse fits as they are, or calibrated on the IH points.
void calibrate_or_keep(const PredictRelations& rel, const PredictOptions& o, Attempt& at) {
  at.laws = rel.laws;
  if (!at.calibrated) {
    at.notes.push_back("closure from the collapse's master curves as fitted (not calibrated)");
    return;
  }
  at.cal = calibrate_closure(rel.laws, rel.points, rel.sys, at.mode, rel.phi_JH, o.blend,
                             parse_calibration_weighting(o.calibration_weights));
  const auto& cal = at.cal;
  at.laws = cal.laws;
  at.notes.push_back(
      "closure calibrated on " + std::to_string(cal.after.n) + " IH points (" +
      o.calibration_weights + " weights, " + std::to_string(cal.n_parameters) + " parameters, " +
      std::to_string(cal.iterations) + " iterations, " + cal.message +
      "): RMS ln(closure/data) J " + format_number(cal.before.rms_lnJ) + " -> " +
      format_number(cal.after.rms_lnJ) + ", mu " + format_number(cal.before.rms_lnmu) + " -> " +
      format_number(cal.after.rms_lnmu) + ", Theta_s " + format_number(cal.before.rms_lntheta) +
      " -> " + format_number(cal.after.rms_lntheta));
}

// How far the closure misses its own IH data: the scatter the prediction inherits, warned of
// with what no function of phi can do better (the points' own scatter at given phi).
void warn_closure_misses_data(const PredictRelations& rel, const PredictOptions& o,
                              const Closure& cl, Attempt& at, bool quiet) {
  const auto cf = closure_fit(cl, rel.points);
  std::string miss;
  auto chk = [&](const char* q, const char* relation, double rms) {
    if (rms > std::log(kRangeSlack))
      miss += std::string(miss.empty() ? "" : ", ") + q + " (" + relation +
              ") by a typical factor " + format_number(std::exp(rms));
  };
  chk("J", o.closure == "f1a" ? "F1a_IH/F2" : "F1b/F2", cf.rms_lnJ);
  chk("mu", "F2/F3", cf.rms_lnmu);
  chk("Theta_s", o.closure == "f1a" ? "F3" : "F1b", cf.rms_lntheta);
  if (miss.empty()) return;
  const auto fl = phi_function_floor(rel.points);
  const std::string w = "warning: the " + o.closure + " closure misses the " +
                        std::to_string(cf.n) + " IH points it was built from: " + miss +
                        "; no closure can do much better: at given phi (bins of 0.01) the points "
                        "themselves scatter by a typical factor " +
                        format_number(std::exp(fl.rms_lnJ)) + " in J, " +
                        format_number(std::exp(fl.rms_lntheta)) + " in Theta_s, " +
                        format_number(std::exp(fl.rms_lnmu)) +
                        " in mu (J at given phi differs between runs: the scaling relations do not "
                        "collapse these data; expect errors of that size)";
  if (!quiet) std::cerr << w << "\n";
  at.notes.push_back(w);
}

// --closure-table: the closure's J, mu, Theta_s(phi) on the solver's range.
void write_closure_table(const std::string& path, const Closure& cl) {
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
  write_csv(path, {"phi", "J", "mu", "Theta_s"}, {ph, J, mu, th});
}

// Step 2: the closure of one attempt, checked against the data, on the solver's phi range;
// --xi-fit fits xi with it.
Closure build_closure(const PredictRelations& rel, const PredictOptions& o, PredictionRun& r,
                      Attempt& at) {
  calibrate_or_keep(rel, o, at);
  Closure cl(at.laws, rel.sys, at.mode, rel.phi_JH, o.blend);
  if (at.calibrated)
    cl.set_largest_root(at.cal.largest_root);
  else
    choose_root_rule(cl, rel.points);
  at.largest_root = cl.largest_root();
  at.cons = closure_lnJ_rms(cl, rel.points, &at.n_cons);
  at.check = closure_interval_check(cl, rel.points, rel.phi_JH);
  at.start = o.start;
  cl.restrict_to_data(data_range(rel.points).phi_lo, r.in.phi_bar);
  if (!o.xi_fit.empty()) {
    const auto fit = fit_xi(cl, o.xi_fit, o.phi == "overlap");
    r.in.xi = fit.xi;
    r.out.xi_source = xi_fit_note(fit, o.xi_fit.size());
  }
  at.scatter = closure_scatter(cl, rel.points);
  warn_closure_misses_data(rel, o, cl, at, r.quiet);
  if (!o.closure_table.empty()) write_closure_table(o.closure_table, cl);
  return cl;
}

// The paper's guess (Lorentzian bumps), refined by LM, then the full solve from it.
PredictResult solve_from_lorentzian(const PredictInput& in, const Closure& cl, Attempt& at) {
  auto lin = in;
  const auto lz = lorentzian_fit(lin, cl);
  at.notes.push_back(
      "Lorentzian bumps alone (the paper's method, LM on the balance): max |residual| " +
      format_number(lz.residual) + " after " + std::to_string(lz.iterations) +
      " iterations; then the full solve from them");
  lin.phi_start = lz.phi;
  lin.P_start = lz.P;
  lin.c_start = lz.c;
  return predict_profiles(lin, cl);
}

// Step 3: the balance solved from --start. From the uniform start (direct, then continuation)
// the Lorentzian guess is tried where that does not converge: it reaches solutions the
// continuation stalls before.
void solve_balance(const PredictOptions& o, const PredictionRun& r, const Closure& cl,
                   Attempt& at) {
  if (o.start == "lorentzian") {
    at.result = solve_from_lorentzian(r.in, cl, at);
    return;
  }
  try {
    at.result = predict_profiles(r.in, cl);
  } catch (const InputError& e) {
    const std::string first = e.what();
    // the Lorentzian bumps are periodic: no fall-back between walls
    if (first.find("did not converge") == std::string::npos || r.in.walls.on) throw;
    try {
      at.result = solve_from_lorentzian(r.in, cl, at);
    } catch (const InputError&) {
      throw InputError(first + " (the Lorentzian start did not converge either)");
    }
    at.start = "lorentzian (the uniform start did not converge)";
    at.notes.push_back("the uniform start did not converge; solved from the Lorentzian guess");
  }
}

// A solution that leaves the data behind the relations is refused, not returned.
void refuse_unphysical(const PredictRelations& rel, const PredictOptions& o, const PredictionRun& r,
                       const Closure& cl, const Attempt& at) {
  const auto viol = physical_violations(at.result, data_range(rel.points), cl.phi_max(),
                                        o.measured.empty() ? std::nan("")
                                        : r.out.walls.on   ? gap_pressure(r.meas, r.out.walls)
                                                           : r.meas.box.P);
  if (!viol.empty())
    throw InputError("predict: the solution of the momentum balance is not physical:" +
                     indented_lines(viol) + "\n  (closure " + o.closure + ", " + o.weights +
                     " weights; try another --closure or --weights, or add data where the "
                     "relations extrapolate)");
}

Attempt solve_with(const PredictRelations& rel, const PredictOptions& o, PredictionRun& r,
                   bool calibrated, ClosureMode mode) {
  Attempt at;
  at.calibrated = calibrated;
  at.mode = mode;
  const Closure cl = build_closure(rel, o, r, at);
  solve_balance(o, r, cl, at);
  refuse_unphysical(rel, o, r, cl, at);
  return at;
}

ClosureMode closure_mode(const std::string& name) {
  return name == "f1a"   ? ClosureMode::f1a
         : name == "f1b" ? ClosureMode::f1b
                         : ClosureMode::automatic;
}

// Steps 2 and 3 with the fall-back of the auto closure for spheres: where F1a's J at the
// hand-over lies below F1b's, the blended J(phi) has a maximum near phi_J^H and the balance
// cannot be solved ("the closure cannot carry the flow"); F1b alone, the paper's relation
// above phi_J^H, is tried before giving up.
Attempt solve(const PredictRelations& rel, const PredictOptions& o, PredictionRun& r) {
  const bool calibrated = o.calibrate == "yes";
  const ClosureMode mode = closure_mode(o.closure);
  try {
    return solve_with(rel, o, r, calibrated, mode);
  } catch (const InputError& e) {
    const std::string first = e.what();
    if (mode != ClosureMode::automatic || rel.sys != System::spheres ||
        first.find("did not converge") == std::string::npos)
      throw;
    Attempt at;
    try {
      at = solve_with(rel, o, r, calibrated, ClosureMode::f1b);
    } catch (const InputError&) {
      throw InputError(first + "\n  (the F1b closure alone did not converge either)");
    }
    at.notes.push_back("the auto closure did not converge (" + first.substr(0, 100) +
                       "...); solved with the F1b closure alone");
    r.out.closure = "f1b (auto did not converge)";
    return at;
  }
}

void record_solution(const PredictRelations& rel, const Attempt& at, PredictionRun& r) {
  r.out.notes = rel.notes;
  for (const auto& l : at.notes) r.out.notes.push_back(l);
  r.out.result = at.result;
  r.out.xi = r.in.xi;
  r.out.start = at.start;
  r.out.closure_rms_lnJ = at.cons;
  r.out.closure_n = at.n_cons;
  r.out.root_rule = at.largest_root ? "largest" : "smallest";
}

// Step 5: draws from the calibration's covariance; uncalibrated, bootstrap refits of the
// master curves.
void add_bands(const PredictRelations& rel, const PredictOptions& o, PredictionRun& r,
               Attempt& at) {
  r.in.phi_start.clear();
  r.out.bands = at.calibrated
                    ? prediction_bands_cov(at.cal, rel.points, rel.sys, at.mode, rel.phi_JH,
                                           o.blend, r.in, r.out.result, o.bands, 4242, &at.scatter)
                    : prediction_bands(rel.points, rel.laws, rel.sys, at.mode, rel.phi_JH, o.blend,
                                       r.in, r.out.result, o.bands, false);
}

}  // namespace

PredictionOutput run_prediction(const PredictRelations& rel, const PredictOptions& o) {
  PredictionRun r = prepare_inputs(rel, o, false);
  Attempt at = solve(rel, o, r);
  record_solution(rel, at, r);
  add_bands(rel, o, r, at);
  if (!o.measured.empty()) {
    if (r.out.walls.on)
      compare_with_measured_walls(o, r);
    else
      compare_with_measured(o, r);
  }
  r.out.closure_check = at.check;
  if (at.calibrated) r.out.calibration_weights = o.calibration_weights;
  if (at.calibrated) r.out.calibrated_laws = at.cal.laws;  // parameters with their errors
  return std::move(r.out);
}

// On the measured run's bins the continuation in the stress-gradient term can stall where a
// stagnation plane meets the jamming end of the closure, and converge on bins twice as wide:
// the discrete stress jump across the plane, (mu_l + mu_{l+1})/dy, grows as the bins narrow
// unless mu vanishes beside the plane, which the closure allows only at its jamming point.
// The probe solves only (no bands, no comparison, no warnings); it is told what to run instead.
std::string coarser_bins_note(const PredictRelations& rel, const PredictOptions& o,
                              const std::string& why) {
  if (o.nbins != 0 || why.find("did not converge") == std::string::npos) return "";
  // the default bins: the measured profile's (across the gap with walls), else 100
  const PredictionRun r0 = prepare_inputs(rel, o, true);
  const std::size_t nb = r0.nb;
  const bool walls = r0.out.walls.on;
  if (nb % 2 != 0 || nb / 2 < 8) return "";
  PredictOptions c = o;
  c.nbins = nb / 2;
  c.bands = 0;
  try {
    PredictionRun r = prepare_inputs(rel, c, true);
    const double P = solve(rel, c, r).result.P;
    return "\n  on bins twice as wide the balance has a solution (P = " + format_number(P) +
           "): --nbins " + std::to_string(nb / 2) +
           (o.measured.empty() ? ""
            : walls            ? ", compared with the measured profile interpolated at them"
                               : ", compared with the measured profile averaged in pairs");
  } catch (const InputError&) {
    return "\n  (on bins twice as wide it has none either)";
  }
}

}  // namespace densus::analysis
