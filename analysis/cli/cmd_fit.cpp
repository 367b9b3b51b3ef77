// `densus-analyze fit FILES...`: the four homogeneous laws of SPEC §7 with uncertainties.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "common_options.hpp"
#include "core/text_io.hpp"
#include "laws/fit_laws.hpp"
#include "laws/points.hpp"
#include "output/fit_results.hpp"

namespace {
struct FitArgs {
  std::vector<std::string> inputs;
  std::string output = "fit", phi = "centre";
  bool unweighted = false;
};

void run_fit(const FitArgs& a) {
  using namespace densus::analysis;
  std::size_t dropped = 0;
  const auto set = load_points(
      a.inputs, a.phi == "overlap" ? PhiEstimator::overlap : PhiEstimator::centre, &dropped);
  const auto hom = set.homogeneous();
  bool weighted = !a.unweighted;
  for (const auto& p : hom)
    if (!(p.J_err > 0 && p.mu_err > 0 && p.theta_err > 0)) weighted = false;
  const auto fits = fit_homogeneous_laws(hom, weighted);
  write_points_h5(a.output + ".h5", "fit", hom, fits);
  write_text(a.output + ".json", laws_json(fits, hom.size(), weighted));
  const std::string text = laws_text(fits);
  write_text(a.output + ".txt", text);
  std::cout << text;
  if (dropped) std::cerr << "note: dropped " << dropped << " unusable points\n";
  std::cout << "wrote " << a.output << ".{h5,json,txt}\n";
}
}  // namespace

void setup_fit(CLI::App& app) {
  auto args = std::make_shared<FitArgs>();
  auto* sub = app.add_subcommand(
      "fit", "Fit mu(J), phi(J), Theta_s(J), phi(Theta_s) to homogeneous state points");
  sub->add_option("inputs", args->inputs,
                  "profile files from `profiles` (homogeneous runs are used) or CSV tables "
                  "with columns phi,J,mu,Theta_s[,*_err][,kind]")
      ->required();
  densus::cli::add_output_option(sub, args->output, "output prefix (default: fit)");
  densus::cli::add_phi_option(sub, args->phi, "phi estimator of profile files: centre or overlap");
  sub->add_flag("--unweighted", args->unweighted,
                "ignore errors; uncertainties scaled by reduced chi^2");
  sub->callback([args] { run_fit(*args); });
}
