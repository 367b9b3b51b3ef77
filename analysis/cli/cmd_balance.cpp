// `densus-analyze balance PROFILES.h5...`: the measured momentum balance of inhomogeneous
// profiles, bin by bin (momentum_balance.hpp), before any prediction; for a wall-bounded run,
// the balance against the stresses its walls took (wall_balance.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common_options.hpp"
#include "core/error.hpp"
#include "core/text_io.hpp"
#include "option_checks.hpp"
#include "output/figures.hpp"
#include "predict/momentum_balance.hpp"
#include "predict/wall_balance.hpp"
#include "profiles/profile_io.hpp"

namespace {
struct BalanceArgs {
  std::vector<std::string> inputs;
  std::string output = "balance", table;
  double max_z = 3;
  bool plot = false;
};

using densus::analysis::Json;
using densus::analysis::ValueError;

Json value_json(const ValueError& v) {
  Json j;
  j.num("value", v.value).num("error", v.error);
  return j;
}

// PREFIX, or PREFIX_<stem> for one of several inputs.
std::string prefix_for(const BalanceArgs& a, const std::string& file) {
  return a.inputs.size() == 1 ? a.output
                              : a.output + "_" + std::filesystem::path(file).stem().string();
}

Json periodic_balance(const BalanceArgs& a, const std::string& file,
                      const densus::analysis::ProfileResult& r,
                      const densus::analysis::ProfileRunInfo& info) {
  using namespace densus::analysis;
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
  const double ld = std::isfinite(b.ld_derived) ? b.ld_derived : b.ld_fit;
  std::vector<double> drag(b.y.size()), res(b.y.size());
  for (std::size_t k = 0; k < b.y.size(); ++k) {
    drag[k] = b.drag_unit[k] / ld;
    res[k] = b.dsigma_dy[k] - drag[k];
  }
  write_csv(prefix_for(a, file) + ".csv",
            {"y", "U", "ux", "phi", "dsigma_xy_dy", "drag", "residual"},
            {b.y, b.U, b.ux, b.phi, b.dsigma_dy, drag, res});
  return j;
}

Json wall_balance(const BalanceArgs& a, const std::string& file,
                  const densus::analysis::ProfileResult& r) {
  using namespace densus::analysis;
  const auto b = check_wall_balance(r, file, a.max_z);
  std::printf("balance %s (%s between walls, %zu bins): %s\n%s", file.c_str(), b.flow.c_str(),
              b.y.size(), wall_balance_line(b).c_str(), wall_balance_text(b).c_str());
  Json j;
  j.str("flow", b.flow)
      .str("walls", "yes")
      .num("nbins", static_cast<double>(b.y.size()))
      .num("n_interior", static_cast<double>(b.n_interior))
      .num("drag_length", b.drag_length)
      .num("max_z", b.max_z)
      .num("closes", b.closes ? 1.0 : 0.0)
      .obj("tau_bottom_profile", value_json(b.tau_bottom_profile))
      .obj("tau_bottom_walls", value_json(b.tau_bottom_walls))
      .num("z_bottom", b.z_bottom)
      .obj("tau_top_profile", value_json(b.tau_top_profile))
      .obj("tau_top_walls", value_json(b.tau_top_walls))
      .num("z_top", b.z_top)
      .obj("drag_per_area_profile", value_json(b.drag_profile))
      .obj("drag_per_area_walls", value_json(b.drag_walls))
      .num("z_drag", b.z_drag)
      .num("z_walls_steady", b.z_steady)
      .obj("sigma_yy_profile", value_json(b.sigma_yy_profile))
      .obj("normal_stress_bottom_walls", value_json(b.normal_bottom_walls))
      .obj("normal_stress_top_walls", value_json(b.normal_top_walls))
      .num("z_normal_bottom", b.z_normal_bottom)
      .num("z_normal_top", b.z_normal_top);
  std::vector<double> region(b.region.begin(), b.region.end()), res(b.y.size());
  for (std::size_t k = 0; k < b.y.size(); ++k) res[k] = b.sigma_xy[k] - b.walls_line[k];
  const std::string prefix = prefix_for(a, file);
  write_csv(prefix + ".csv",
            {"y", "wall_region", "U", "ux", "phi", "sigma_xy", "sigma_xy_err", "drag", "drag_err",
             "integrated_drag", "walls_line", "residual"},
            {b.y, region, b.U, b.ux, b.phi, b.sigma_xy, b.sigma_xy_err, b.drag, b.drag_err, b.G,
             b.walls_line, res});
  if (a.plot)
    for (const auto& f : render(figure_wall_balance(b), prefix))
      std::printf("wrote %s\n", f.c_str());
  return j;
}

void run_balance(const BalanceArgs& a) {
  using namespace densus::analysis;
  Json all;
  for (const auto& file : a.inputs) {
    ProfileResult r;
    ProfileRunInfo info;
    read_profiles_h5(file, r, info);
    info.source = file;  // name the file given in messages
    if (a.plot && !r.walls.on)
      throw InputError("balance --plot: " + file +
                       " is not a wall-bounded run (the figure is that of the walls' balance)");
    all.obj(file, r.walls.on ? wall_balance(a, file, r) : periodic_balance(a, file, r, info));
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
      "gives, and the l_d from the particles' radii; for a wall-bounded run, the stresses on "
      "the walls from the profiles against those the walls took");
  sub->add_option("inputs", args->inputs,
                  "inhomogeneous profile files (sinusoidal, tabulated, or between walls)")
      ->required();
  sub->add_option("--table", args->table,
                  "U of a tabulated flow: CSV with columns y, U (profile files do not store it)");
  sub->add_option("--max-z", args->max_z,
                  "walls: the largest |z| (difference over its error) of each wall's shear "
                  "stress and of the drag for which the balance counts as closed (default 3)")
      ->check(densus::cli::number_in(0, 1e6, true, false, "0 < max-z <= 1e6"));
  sub->add_flag("--plot", args->plot,
                "walls: also draw PREFIX[_<stem>].png/.svg: sigma_xy across the gap against "
                "the walls' line tau_bottom - int f dy, and the drag per volume");
  densus::cli::add_output_option(
      sub, args->output,
      "output prefix (default: balance): PREFIX.json, PREFIX[_<stem>].csv per bin "
      "(drag at the derived l_d, else the fitted)");
  sub->callback([args] { run_balance(*args); });
}
