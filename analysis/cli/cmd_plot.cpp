// `densus-analyze plot KIND INPUT`: one figure (PNG + SVG, with its data and gnuplot script).
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "common_options.hpp"
#include "core/error.hpp"
#include "output/collapse_results.hpp"
#include "output/figures.hpp"
#include "output/fit_results.hpp"
#include "output/prediction_results.hpp"
#include "profiles/profile_io.hpp"
#include "profiles/run_reader.hpp"

namespace {
struct PlotArgs {
  std::string kind, input, output, weights = "paper";
  std::vector<std::string> extra;
};

void run_plot(const PlotArgs& a) {
  using namespace densus::analysis;
  Figure fig;
  if (a.kind == "profiles") {
    ProfileResult r;
    ProfileRunInfo info;
    read_profiles_h5(a.input, r, info);
    fig = figure_profiles(r, info);
  } else if (a.kind == "rheology") {
    fig = figure_rheology(RunReader(a.input));
  } else if (a.kind == "laws") {
    auto pts = read_points_h5(a.input);
    for (const auto& e : a.extra) {  // inhomogeneous points from collapse results, for contrast
      for (const auto& p : read_points_h5(e))
        if (!p.homogeneous) pts.push_back(p);
    }
    fig = figure_laws(pts, read_laws_h5(a.input));
  } else if (a.kind == "collapse") {
    fig = figure_collapse(read_collapse_h5(a.input), a.weights == "optimum");
  } else if (a.kind == "quality") {
    fig = figure_quality(read_collapse_h5(a.input));
  } else {
    fig = figure_prediction(read_prediction_h5(a.input));
  }
  const std::string out = a.output.empty() ? a.kind : a.output;
  for (const auto& f : render(fig, out)) std::cout << "wrote " << f << "\n";
}
}  // namespace

void setup_plot(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  auto* sub = app.add_subcommand("plot", "Draw one figure as PNG and SVG (gnuplot)");
  sub->add_option("kind", args->kind,
                  "profiles (profile file), rheology (run file: mu, J, P, Z against strain), "
                  "laws (fit result), collapse, quality (collapse result), prediction (predict "
                  "result)")
      ->required()
      ->check(CLI::IsMember({"profiles", "rheology", "laws", "collapse", "quality", "prediction"}));
  sub->add_option("input", args->input, "result or run file (.h5)")->required();
  sub->add_option("--with", args->extra,
                  "laws: also draw the inhomogeneous points of these collapse results");
  sub->add_option("--weights", args->weights, "collapse: paper or optimum weights")
      ->check(CLI::IsMember({"paper", "optimum"}));
  densus::cli::add_output_option(sub, args->output, "output prefix (default: the kind)");
  sub->callback([args] { run_plot(*args); });
}
