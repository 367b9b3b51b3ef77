// densus-analyze: one subcommand per file (cmd_<name>.cpp, each with setup_<name>).
#include <CLI/CLI.hpp>
#include <iostream>
#include <string>

void setup_profiles(CLI::App& app);
void setup_fit(CLI::App& app);
void setup_collapse(CLI::App& app);
void setup_predict(CLI::App& app);
void setup_balance(CLI::App& app);
void setup_plot(CLI::App& app);
void setup_report(CLI::App& app);

namespace {

// CLI11 says "Could not convert: --bin-width = abc" for a value that is not of the option's
// type; this says what was expected ("--bin-width = abc is not a number").
std::string conversion_message(const CLI::App& app, const std::string& what) {
  const std::string prefix = "Could not convert: ";
  const auto eq = what.find(" = ");
  if (what.rfind(prefix, 0) != 0 || eq == std::string::npos) return what;
  const std::string name = what.substr(prefix.size(), eq - prefix.size());
  std::string expected = "not of the option's type";
  for (const CLI::App* sub : app.get_subcommands()) {
    const CLI::Option* opt = nullptr;
    try {
      opt = sub->get_option(name);
    } catch (const CLI::OptionNotFound&) {
      continue;
    }
    const std::string type = opt->get_type_name();
    if (type.find("FLOAT") != std::string::npos)
      expected = "not a number";
    else if (type.find("INT") != std::string::npos)
      expected = "not an integer";
  }
  return what.substr(prefix.size()) + " is " + expected;
}

}  // namespace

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
    const std::string what = dynamic_cast<const CLI::ConversionError*>(&e)
                                 ? conversion_message(app, e.what())
                                 : std::string(e.what());
    std::cerr << "densus-analyze: error: " << what << " (see densus-analyze --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "densus-analyze: error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
