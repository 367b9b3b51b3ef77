// `densus-analyze predict`: profiles phi, J, mu, Theta_s, P from the imposed flow (SPEC §8).
// Parse the options, read the relations, run the pipeline (predict/pipeline.hpp), write.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>

#include "common_options.hpp"
#include "core/error.hpp"
#include "core/text_io.hpp"
#include "option_checks.hpp"
#include "output/collapse_results.hpp"
#include "output/prediction_results.hpp"
#include "predict/closure_options.hpp"
#include "predict/pipeline.hpp"

namespace {
struct PredictArgs {
  densus::analysis::PredictOptions opt;
  std::string output = "prediction";
  bool allow_unconstrained = false;
  double phi_JIH = std::nan("");  // F1b's and F3's jamming point fixed (NaN: the collapse's)
};

// optimum: the optimised weights under the F1b closure's invertibility (what collapse puts
// in laws_optimum); optimum-free: the relations' own optima, where the constraint moved them
std::vector<densus::analysis::LawFit> master_curves_of(const densus::analysis::CollapseOutput& col,
                                                       const std::string& weights) {
  return weights == "paper"                                      ? col.laws_paper
         : weights == "optimum" || col.laws_optimum_free.empty() ? col.laws_optimum
                                                                 : col.laws_optimum_free;
}

// Master curves the data do not constrain would make the closure an extrapolation: with
// calibration the closure's own fit to the IH points pins them, and every solution is checked
// against the data's ranges, so they are reported; only `--calibrate no` refuses them.
void check_constrained(const densus::analysis::CollapseOutput& col, const PredictArgs& a,
                       densus::analysis::PredictRelations& rel) {
  using namespace densus::analysis;
  const auto& o = a.opt;
  std::vector<std::string> bad;
  for (const auto& l : rel.laws) {
    const bool used = l.name == "F2" || l.name == "F3" || (l.name == "F1b" && o.closure != "f1a") ||
                      (l.name == "F1a_IH" && o.closure != "f1b");
    if (!used) continue;
    for (const auto& w : unconstrained_parameters(l, col.points, col.phi_JH)) bad.push_back(w);
  }
  if (bad.empty()) return;
  if (o.calibrate == "no" && !a.allow_unconstrained)
    throw InputError(
        "predict: the " + o.weights +
        " master curves have parameters the data do not constrain:" + indented_lines(bad) +
        "\n  add data there, fix the jamming point (collapse --phi-JIH), calibrate "
        "the closure (--calibrate yes), or pass --allow-unconstrained");
  std::cerr << "warning: master-curve parameters the collapse does not constrain:"
            << indented_lines(bad) << "\n";
  rel.notes.push_back("collapse: " + std::to_string(bad.size()) +
                      " master-curve parameters not constrained by the data (see collapse.txt)");
}

// The relations of --relations with the chosen weights, --phi-JIH applied, and their notes.
densus::analysis::PredictRelations read_relations(const PredictArgs& a) {
  using namespace densus::analysis;
  const auto col = read_collapse_h5(a.opt.relations);
  PredictRelations rel;
  rel.sys = col.system == "rods" ? System::rods : System::spheres;
  rel.phi_JH = col.phi_JH;
  rel.points = col.points;
  rel.laws = master_curves_of(col, a.opt.weights);
  rel.drag_length = col.drag_length;
  rel.drag_length_source = col.drag_length_source;
  if (std::isfinite(a.phi_JIH)) {
    const std::size_t above = fix_jamming_point(rel.laws, a.phi_JIH, col.points);
    rel.notes.push_back("phi_J^IH of F1b and F3 fixed at " + format_number(a.phi_JIH) +
                        " (--phi-JIH); " + std::to_string(above) +
                        " IH points at or above it, which the closure cannot reproduce");
  }
  const auto& cc = col.closure_constraint;
  if (a.opt.weights == "optimum" && cc.checked && !cc.feasible) {
    std::cerr << "warning: collapse: " << cc.note << "\n";
    rel.notes.push_back("collapse: " + cc.note);
  }
  check_constrained(col, a, rel);
  return rel;
}

void run_predict(const PredictArgs& a) {
  using namespace densus::analysis;
  const PredictRelations rel = read_relations(a);
  try {
    const std::string text = write_prediction_files(a.output, run_prediction(rel, a.opt));
    std::cout << text << "wrote " << a.output << ".{h5,csv,txt} and " << a.output
              << "_closure_check.csv\n";
  } catch (const InputError& e) {
    throw InputError(e.what() + coarser_bins_note(rel, a.opt, e.what()));
  }
}
}  // namespace

void setup_predict(CLI::App& app) {
  auto args = std::make_shared<PredictArgs>();
  auto& opt = args->opt;
  auto* sub = app.add_subcommand(
      "predict",
      "Solve the momentum balance with the fitted scaling relations for phi(y), J, "
      "mu, Theta_s and P from the imposed U(y)");
  sub->add_option("--relations", opt.relations, "collapse result (.h5) from `collapse`")
      ->required();
  sub->add_option("--weights", opt.weights,
                  "master curves with the paper's weights, the optimised ones (optimum: kept where "
                  "the F1b closure is invertible, see collapse.txt) or the relations' own optima "
                  "(optimum-free)")
      ->check(CLI::IsMember({"paper", "optimum", "optimum-free"}));
  sub->add_option("--closure", opt.closure,
                  "auto (spheres: F1a below phi_J^H, F1b above, blended; rods: F1b), f1a, f1b")
      ->check(CLI::IsMember({"auto", "f1a", "f1b"}));
  using densus::cli::integer_in;
  using densus::cli::number_in;
  sub->add_option("--kappa", opt.kappa, "amplitude of U = kappa sin(2 pi y/Ly)")
      ->check(number_in(0, 1e6, true, false, "0 < kappa <= 1e6"));
  sub->add_option("--Ly", opt.ly, "box height (period of U)")
      ->check(number_in(0, 1e6, true, false, "0 < Ly <= 1e6 (units of a)"));
  sub->add_option("--nbins", opt.nbins, "number of bins (default: as --measured, else 100)")
      ->check(integer_in(4, 100000));
  sub->add_option("--table", opt.table, "tabulated periodic U: CSV with columns y,U");
  sub->add_option("--phi-bar", opt.phi_bar, "mean volume fraction (default: from --measured)")
      ->check(number_in(0, 0.74, true, true, "0 < phi_bar < 0.74"));
  sub->add_option("--measured", opt.measured,
                  "inhomogeneous profile file to compare with (RMS relative errors)");
  densus::cli::add_phi_option(
      sub, opt.phi, "phi estimator of --measured: overlap (default, as collapse) or centre");
  sub->add_option("--drag-length", opt.drag_length,
                  "l_d of the (2 l_d/(9 phi)) dmu/dy term, in units of a (spheres <a^3>/(a^2 <a>): "
                  "1.56 for equal numbers of a and 1.4a; default: the relations' l_d from the "
                  "IH runs' radii, else --measured's, else 1 as in the paper's Eq. 22)")
      ->check(number_in(0, 100, true, false, "0 < l_d <= 100 (units of a)"));
  sub->add_option("--blend-width", opt.blend,
                  "width in phi of the F1a/F1b blend at phi_J^H (auto closure, default 0.005)")
      ->check(number_in(0, 0.1, true, false, "0 < blend width <= 0.1 (in phi)"));
  sub->add_option("--start", opt.start,
                  "solver start: uniform phi_bar (default) or lorentzian (the paper's bumps at "
                  "the stagnation points of U, fitted first)")
      ->check(CLI::IsMember({"uniform", "lorentzian"}));
  sub->add_option("--bands", opt.bands,
                  "draws for the 68 % bands (default 40; 0: none): from the calibrated closure's "
                  "parameter covariance, or bootstrap refits with --calibrate no")
      ->check(integer_in(0, 100000));
  sub->add_option("--calibrate", opt.calibrate,
                  "refit the closure's master curves together on the IH points, the collapse "
                  "fits as priors (default yes; no: the collapse fits as they are)")
      ->check(CLI::IsMember({"yes", "no"}));
  sub->add_option("--calibration-weights", opt.calibration_weights,
                  "how the calibration weighs the points: with-homogeneous (default: IH bins "
                  "and homogeneous points, each set the same total weight), bins (each IH bin "
                  "1), phi-intervals (each phi interval of 0.02 the same weight), errors (each "
                  "residual its inverse log variance)")
      ->check(CLI::IsMember(densus::analysis::calibration_weighting_names()));
  sub->add_option("--closure-table", opt.closure_table,
                  "also write the closure J, mu, Theta_s(phi) on the solver's phi range (CSV)");
  sub->add_option("--phi-JIH", args->phi_JIH,
                  "fix phi_J^IH of F1b and F3 at this value in the closure and its calibration "
                  "(default: the collapse's, kept above the densest IH bin by the calibration)")
      ->check(number_in(0.5, 0.74, false, true, "0.5 <= phi_J^IH < 0.74"));
  sub->add_option("--xi", opt.xi,
                  "cooperativity length of the nonlocal Theta_s closure, Theta_s - xi^2 "
                  "Theta_s'' = Theta_s^local (units of a; default 0: the paper's local closure)")
      ->check(number_in(0, 1e6, false, false, "0 <= xi <= 1e6 (units of a; at most Ly)"));
  sub->add_option("--xi-fit", opt.xi_fit,
                  "fit xi on these inhomogeneous profiles (the training runs) instead of --xi")
      ->excludes("--xi");
  sub->add_option("--walls", opt.walls,
                  "wall-bounded gap: the wall planes Y0 Y1 (default: from the run file of "
                  "--measured when it is wall-bounded, its y_bottom, y_top)")
      ->expected(2);
  sub->add_option("--wall-velocity", opt.wall_velocity,
                  "the walls' velocities VB VT along x (default: the run's, -+wall_speed for "
                  "couette, 0 0 for channel)")
      ->expected(2);
  sub->add_option("--wall-flow", opt.wall_flow,
                  "imposed flow between the walls: couette (U linear between VB and VT) or "
                  "channel (U = 4 u_max s (1 - s)); default: the run's; --table for any U(y)")
      ->check(CLI::IsMember({"couette", "channel"}));
  sub->add_option("--u-max", opt.u_max, "channel: centre-line speed of U (default: the run's)");
  sub->add_option("--no-slip-offset", opt.no_slip_offset,
                  "walls: no slip (u = the wall's velocity) this far into the gap from each wall "
                  "plane, e.g. a wall particle's radius for the wall layer's surface (default 0: "
                  "at the wall planes)")
      ->check(number_in(0, 1e6, false, false, "0 <= offset <= 1e6 (units of a)"));
  sub->add_option("--slip-length", opt.slip_length,
                  "walls: Navier slip length b at the no-slip planes, u - V = b du/dn (n into the "
                  "gap; default 0: no slip); the measured slip of a run: its interior u(y) "
                  "extrapolated to the wall planes")
      ->check(number_in(0, 1e6, false, false, "0 <= b <= 1e6 (units of a)"));
  sub->add_option("--near-wall-width", opt.near_wall_width,
                  "walls: bins whose centres lie within this of a wall plane are left out of the "
                  "second set of RMS errors (default 2.8: one large diameter)")
      ->check(number_in(0, 1e6, false, false, "0 <= width <= 1e6 (units of a)"));
  sub->add_flag("--allow-unconstrained", args->allow_unconstrained,
                "predict even when master-curve parameters are not constrained by the data");
  densus::cli::add_output_option(sub, args->output, "output prefix (default: prediction)");
  sub->callback([args] { run_predict(*args); });
}
