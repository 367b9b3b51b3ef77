// `densus-analyze report`: all figures plus a one-page Markdown report with the numbers.
#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "common_options.hpp"
#include "output/report.hpp"

void setup_report(CLI::App& app) {
  auto args = std::make_shared<densus::analysis::ReportInputs>();
  auto* sub = app.add_subcommand("report",
                                 "Figures (PNG + SVG) and report.md tying together "
                                 "profiles, fits, collapses and predictions");
  sub->add_option("--fit", args->fit, "result of `fit` (.h5)");
  sub->add_option("--collapse", args->collapse, "result of `collapse` (.h5)");
  sub->add_option("--prediction", args->predictions, "results of `predict` (.h5), one or more");
  sub->add_option("--profiles", args->profiles, "profile files (the first three are drawn)");
  sub->add_option("--title", args->title, "report title");
  densus::cli::add_output_option(sub, args->output_dir, "output directory (default: report)");
  sub->callback([args] { std::cout << "wrote " << densus::analysis::write_report(*args) << "\n"; });
}
