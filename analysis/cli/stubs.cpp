#include <CLI/CLI.hpp>
void setup_predict(CLI::App&) {}
void setup_plot(CLI::App&) {}
void setup_report(CLI::App&) {}
