// densus-analyze: one subcommand per file (cmd_<name>.cpp, each with setup_<name>).
#include <CLI/CLI.hpp>
#include <iostream>

void setup_profiles(CLI::App& app);
void setup_fit(CLI::App& app);
void setup_collapse(CLI::App& app);
void setup_predict(CLI::App& app);
void setup_balance(CLI::App& app);
void setup_plot(CLI::App& app);
void setup_report(CLI::App& app);

int main(int argc, char** argv) {
  CLI::App app{
      "densus-analyze: coarse-grained profiles, constitutive fits, scaling collapses, "
      "predictions and figures for densus run files (docs/ANALYSIS.md)"};
  app.require_subcommand(1);
  setup_profiles(app);
  setup_fit(app);
  setup_collapse(app);
  setup_predict(app);
  setup_balance(app);
  setup_plot(app);
  setup_report(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0 as CLI11 does; a bad command line is one line and exit
    // status 2, as for every other bad input (docs/ERRORS.md).
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "densus-analyze: error: " << e.what() << " (see densus-analyze --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "densus-analyze: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
