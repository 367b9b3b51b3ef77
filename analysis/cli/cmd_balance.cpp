// `densus-analyze balance PROFILES.h5...`: the measured momentum balance of inhomogeneous
// profiles, bin by bin (momentum_balance.hpp), before any prediction.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common_options.hpp"
#include "core/text_io.hpp"
#include "predict/momentum_balance.hpp"
#include "profiles/profile_io.hpp"

namespace {
struct BalanceArgs {
  std::vector<std::string> inputs;
  std::string output = "balance", table;
};

void run_balance(const BalanceArgs& a) {
  using namespace densus::analysis;
  Json all;
  for (const auto& file : a.inputs) {
    ProfileResult r;
    ProfileRunInfo info;
    read_profiles_h5(file, r, info);
    info.source = file;  // name the file given in messages
    const auto U = imposed_flow(r, info, a.table);
    const auto b = check_balance(r, U);
    std::printf("balance %s (%s, %zu bins): %s\n", file.c_str(), info.flow.c_str(), b.y.size(),
                balance_summary(b).c_str());
    Json j;
    j.str("flow", info.flow)
        .num("nbins", static_cast<double>(b.y.size()))
        .num("drag_length_fit", b.ld_fit)
        .num("drag_length_fit_err", b.ld_fit_err)
        .num("chi2_dof", b.chi2_dof)
        .num("drag_length_derived", b.ld_derived)
        .num("residual_over_drag_derived", b.rel_residual_derived)
        .num("residual_over_drag_fit", b.rel_residual_fit)
        .num("noise_over_drag", b.rel_noise);
    all.obj(file, j);
    // per bin: one CSV per input (the stem added when there are several)
    const std::string csv =
        a.inputs.size() == 1
            ? a.output + ".csv"
            : a.output + "_" + std::filesystem::path(file).stem().string() + ".csv";
    const double ld = std::isfinite(b.ld_derived) ? b.ld_derived : b.ld_fit;
    std::vector<double> drag(b.y.size()), res(b.y.size());
    for (std::size_t k = 0; k < b.y.size(); ++k) {
      drag[k] = b.drag_unit[k] / ld;
      res[k] = b.dsigma_dy[k] - drag[k];
    }
    write_csv(csv, {"y", "U", "ux", "phi", "dsigma_xy_dy", "drag", "residual"},
              {b.y, b.U, b.ux, b.phi, b.dsigma_dy, drag, res});
  }
  write_text(a.output + ".json", all.dump() + "\n");
  std::printf("wrote %s.json and the per-bin CSV\n", a.output.c_str());
}
}  // namespace

void setup_balance(CLI::App& app) {
  auto args = std::make_shared<BalanceArgs>();
  auto* sub = app.add_subcommand(
      "balance",
      "Measured momentum balance of inhomogeneous profiles: stress gradient against the drag "
      "bin by bin (residual relative to the drag), the l_d a fit of the integrated balance "
      "gives, and the l_d from the particles' radii");
  sub->add_option("inputs", args->inputs, "inhomogeneous profile files (sinusoidal or tabulated)")
      ->required();
  sub->add_option("--table", args->table,
                  "U of a tabulated flow: CSV with columns y, U (profile files do not store it)");
  densus::cli::add_output_option(
      sub, args->output,
      "output prefix (default: balance): PREFIX.json, PREFIX[_<stem>].csv per bin "
      "(drag at the derived l_d, else the fitted)");
  sub->callback([args] { run_balance(*args); });
}
