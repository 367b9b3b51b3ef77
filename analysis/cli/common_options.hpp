// The options several subcommands share, declared once so that their names and checks agree;
// each subcommand says in the help what the option means for it.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace densus::cli {

// -o,--output: the prefix (or file, or folder) the subcommand writes to.
inline CLI::Option* add_output_option(CLI::App* sub, std::string& output, const std::string& help) {
  return sub->add_option("-o,--output", output, help);
}

// --phi: the estimator of phi read from profile files (bin centres or slab overlaps).
inline CLI::Option* add_phi_option(CLI::App* sub, std::string& phi, const std::string& help) {
  return sub->add_option("--phi", phi, help)->check(CLI::IsMember({"centre", "overlap"}));
}

}  // namespace densus::cli
