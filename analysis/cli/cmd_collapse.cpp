// `densus-analyze collapse FILES...`: scaling relations of SPEC §7 on mixed H and IH data.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <memory>

#include "collapse/closure_weights.hpp"
#include "collapse/optimiser.hpp"
#include "collapse/relations.hpp"
#include "common_options.hpp"
#include "core/text_io.hpp"
#include "laws/fit_laws.hpp"
#include "laws/master_curves.hpp"
#include "laws/points.hpp"
#include "option_checks.hpp"
#include "output/collapse_results.hpp"
#include "profiles/drag_length.hpp"

namespace {
struct CollapseArgs {
  std::vector<std::string> inputs;
  std::string output = "collapse", system = "spheres", phi = "overlap";
  std::size_t bootstrap = 100;
  double phi_JH = std::nan(""), phi_JIH = std::nan("");
};

void run_collapse(const CollapseArgs& a) {
  using namespace densus::analysis;
  std::size_t dropped = 0;
  const auto set = load_points(
      a.inputs, a.phi == "overlap" ? PhiEstimator::overlap : PhiEstimator::centre, &dropped);
  const System sys = a.system == "rods" ? System::rods : System::spheres;
  CollapseOutput out;
  out.system = a.system;
  out.points = set.points;
  out.phi_JH = a.phi_JH;
  const auto ld = common_drag_length(set.drag_length_runs, set.drag_length);
  out.drag_length = ld.value;
  out.drag_length_source = ld.source;
  if (!ld.warning.empty()) std::cerr << "warning: " << ld.warning << "\n";
  const auto hom = set.homogeneous();
  if (!std::isfinite(out.phi_JH) && hom.size() >= 4) {
    bool w = true;
    for (const auto& p : hom) w = w && p.J_err > 0 && p.mu_err > 0 && p.theta_err > 0;
    out.phi_JH = fit_homogeneous_laws(hom, w)[1].value[0];
  }
  auto spec = paper_spec(sys);
  spec.phi_JIH = a.phi_JIH;
  out.laws_paper = fit_master_curves(set.points, spec, out.phi_JH);
  auto opt_spec = spec;
  const auto rels = relations(spec);
  for (const auto& rel : rels) {
    const auto o = optimise_relation(rel, set.points, a.bootstrap);
    out.optima.push_back(o);
    if (o.relation == "F2") {
      opt_spec.f2_p = o.optimum;
      opt_spec.f2_q = 2 - o.optimum;
    } else if (o.relation == "F3") {
      opt_spec.f3_r = o.optimum;
    } else if (o.relation == "F1b") {
      opt_spec.f1b_s = o.optimum;
    }
  }
  out.laws_optimum = fit_master_curves(set.points, opt_spec, out.phi_JH);
  // predict inverts F1b, F2 and F3 together: weights optimised one relation at a time can make
  // that inversion fold; the constrained weights are the ones predict --weights optimum uses
  out.closure_constraint =
      constrain_closure_weights(rels, set.points, out.optima, out.laws_optimum);
  const auto& k = out.closure_constraint;
  if (k.moved && k.feasible) {
    out.laws_optimum_free = out.laws_optimum;
    opt_spec.f3_r = k.constrained.r;
    opt_spec.f1b_s = k.constrained.s;
    out.laws_optimum = fit_master_curves(set.points, opt_spec, out.phi_JH);
  }
  write_collapse_h5(a.output + ".h5", out);
  write_text(a.output + ".json", collapse_json(out));
  const auto text = collapse_text(out);
  write_text(a.output + ".txt", text);
  std::cout << text;
  if (dropped) std::cerr << "note: dropped " << dropped << " unusable points\n";
  std::cout << "wrote " << a.output << ".{h5,json,txt}\n";
}
}  // namespace

void setup_collapse(CLI::App& app) {
  auto args = std::make_shared<CollapseArgs>();
  auto* sub = app.add_subcommand(
      "collapse",
      "Master curves F1a, F1b, F2, F3 with the paper's weights, and the weights "
      "that optimise the collapse (Houdayer-Hartmann quality, S+1 and bootstrap)");
  sub->add_option("inputs", args->inputs, "profile files (H and IH runs) or CSV tables")
      ->required();
  densus::cli::add_output_option(sub, args->output, "output prefix (default: collapse)");
  sub->add_option("--system", args->system, "spheres (frictional) or rods (frictionless)")
      ->check(CLI::IsMember({"spheres", "rods"}));
  densus::cli::add_phi_option(
      sub, args->phi,
      "phi estimator of inhomogeneous profiles: overlap (default: exact slab-sphere "
      "overlap) or centre (the paper's; with bins of ~2a it layers: +-0.1 bin to bin)");
  sub->add_option("--bootstrap", args->bootstrap,
                  "bootstrap replicas over data sets for the weight uncertainty (default 100; "
                  "0: none)")
      ->check(densus::cli::integer_in(0, 100000));
  sub->add_option("--phi-JH", args->phi_JH,
                  "homogeneous jamming fraction splitting F1a (default: fitted from the H "
                  "points, phi = phi_J^H - B J^beta)")
      ->check(densus::cli::number_in(0, 0.74, true, true, "0 < phi_J^H < 0.74"));
  sub->add_option("--phi-JIH", args->phi_JIH,
                  "fix phi_J^IH of F1b and F3 at this value (default: fitted; the paper finds it "
                  "close to random close packing, ~0.64)")
      ->check(densus::cli::number_in(0, 0.74, true, true, "0 < phi_J^IH < 0.74"));
  sub->callback([args] { run_collapse(*args); });
}
