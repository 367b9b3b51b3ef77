// `densus-analyze profiles RUN.h5`: coarse-grained y-profiles (SPEC §6) into an HDF5 file.
// With several inputs (run files, or profile files written by this command), the profile of
// their state point averaged over the runs (profile_average.hpp), e.g. over seeds.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>
#include <vector>

#include "common_options.hpp"
#include "core/error.hpp"
#include "option_checks.hpp"
#include "predict/momentum_balance.hpp"
#include "predict/wall_balance.hpp"
#include "profiles/lammps_run.hpp"
#include "profiles/profile_average.hpp"
#include "profiles/profile_io.hpp"
#include "profiles/profiles.hpp"
#include "profiles/run_reader.hpp"

namespace {
struct ProfilesArgs {
  std::vector<std::string> inputs;
  std::string output, csv, pressure = "uniform", stress = "centre", particles = "auto";
  std::string source = "auto";
  const CLI::Option* delta_option = nullptr;  // given on the command line?
  double bin_width = 1.0, delta = 0.1, t_start = std::nan(""), t_end = INFINITY;
  std::size_t stride = 1;
  // LAMMPS dumps (docs/ANALYSIS.md, "LAMMPS runs"): the flow comes from these options or the log
  densus::analysis::LammpsFlow lammps;
  std::string lammps_log, save_run;
  bool lammps_input = false;
};

densus::analysis::LammpsFlow lammps_flow(const ProfilesArgs& a) {
  auto f = a.lammps;
  if (!a.lammps_log.empty()) densus::analysis::read_lammps_log(a.lammps_log, f);  // options win
  return f;
}

densus::analysis::ProfileOptions options(const ProfilesArgs& a) {
  using namespace densus::analysis;
  ProfileOptions opt;
  opt.bin_width = a.bin_width;
  opt.delta = a.delta;
  opt.delta_given = a.delta_option && a.delta_option->count() > 0;
  if (std::isfinite(a.t_start)) opt.t_start = a.t_start;
  opt.t_end = a.t_end;
  opt.stride = a.stride;
  opt.pressure = a.pressure == "local" ? PressureMode::local : PressureMode::uniform;
  opt.stress = a.stress == "line" ? StressBinning::line : StressBinning::centre;
  opt.particles = a.particles == "spheres"   ? ParticleMode::spheres
                  : a.particles == "bodies"  ? ParticleMode::bodies
                  : a.particles == "members" ? ParticleMode::members
                                             : ParticleMode::automatic;
  opt.source = a.source == "sums"        ? ProfileSource::sums
               : a.source == "snapshots" ? ProfileSource::snapshots
                                         : ProfileSource::automatic;
  return opt;
}

// The bin of the largest value of `key(k)` among `bins` (not empty).
template <class Key>
std::size_t arg_max(const std::vector<std::size_t>& bins, Key key) {
  std::size_t best = bins.front();
  for (const std::size_t k : bins)
    if (key(k) > key(best)) best = k;
  return best;
}

// Homogeneous shear: the whole-box rheology. Any other flow: box mu and J mean nothing there
// (sigma_xy changes sign across the box and averages to ~0), so the summary gives what the
// profiles say instead: the migration (phi range across y), the box P and the largest |mu|.
void print_summary(const densus::analysis::ProfileResult& r,
                   const densus::analysis::ProfileRunInfo& info) {
  const auto& b = r.box;
  if (info.homogeneous) {
    std::printf("box: phi = %.5f", b.phi);
    if (b.phi_err > 0) std::printf(" +- %.2g", b.phi_err);  // pressure-imposed: measured
    std::printf("  P = %.5g +- %.2g  mu = %.5g +- %.2g  Theta_s = %.4g +- %.2g", b.P, b.P_err, b.mu,
                b.mu_err, b.theta, b.theta_err);
    if (std::isfinite(b.J)) std::printf("  J = %.5g +- %.2g", b.J, b.J_err);
    std::printf("\n");
    return;
  }
  std::printf("box: phi = %.5f  P = %.5g +- %.2g (no box mu or J: %s flow)\n", b.phi, b.P, b.P_err,
              info.flow.c_str());
  // with walls, the gap's interior: the wall layers hold no suspension (phi 0, no shear) and
  // the near-wall layers are ordered by the wall, so either would set the range
  std::vector<std::size_t> bins;
  for (std::size_t k = 0; k < r.y.size(); ++k)
    if (r.wall_region.empty() || r.wall_region[k] == 0) bins.push_back(k);
  if (bins.empty()) return;
  const std::size_t n = bins.size();
  const auto& phi = r.phi.value;
  const auto& err = r.phi.error;
  const std::size_t hi = arg_max(bins, [&](std::size_t k) { return phi[k]; });
  const std::size_t lo = arg_max(bins, [&](std::size_t k) { return -phi[k]; });
  const std::size_t mu_max = arg_max(bins, [&](std::size_t k) {
    return std::isfinite(r.mu.value[k]) ? std::abs(r.mu.value[k]) : -1.0;
  });
  // Migration: mean phi of the quarter of the bins sheared least minus that of the quarter
  // sheared most (measured |du_x/dy|), the contrast shear-induced migration builds; a
  // max - min would pick up the scatter of single bins instead.
  std::vector<std::size_t> order = bins;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) {
    return std::abs(r.gammadot.value[i]) < std::abs(r.gammadot.value[j]);
  });
  const std::size_t q = std::max<std::size_t>(1, n / 4);
  auto quarter_mean = [&](std::size_t first, double& e) {
    double sum = 0, var = 0;
    for (std::size_t k = first; k < first + q; ++k) {
      sum += phi[order[k]];
      var += err[order[k]] * err[order[k]];
    }
    e = std::sqrt(var) / static_cast<double>(q);
    return sum / static_cast<double>(q);
  };
  double e_quiet = 0, e_sheared = 0;
  const double quiet = quarter_mean(0, e_quiet), sheared = quarter_mean(n - q, e_sheared);
  std::printf(
      "profiles: migration%s: phi %.4f in the quarter of the bins sheared least, %.4f in the "
      "quarter sheared most: contrast %+.4f +- %.2g; phi from %.4f (y = %.3g) to %.4f (y = "
      "%.3g); max |mu| = %.4g +- %.2g at y = %.3g\n",
      r.wall_region.empty() ? "" : " (the gap's interior, wall_region 0)", quiet, sheared,
      quiet - sheared, std::hypot(e_quiet, e_sheared), phi[lo], r.y[lo], phi[hi], r.y[hi],
      std::abs(r.mu.value[mu_max]), r.mu.error[mu_max], r.y[mu_max]);
  // the measured momentum balance (`balance`): a coarse-graining or unit error shows here
  if (r.walls.on) {
    try {
      const auto bal = check_wall_balance(r, info.source);
      std::printf("balance: %s (`densus-analyze balance` for the numbers)\n",
                  wall_balance_line(bal).c_str());
    } catch (const densus::analysis::InputError& e) {
      std::printf("balance: not checked (%s)\n", e.what());
    }
  } else if (info.flow == "tabulated") {
    std::printf("balance: tabulated flow: run `densus-analyze balance PROFILE --table U.csv`\n");
  } else {
    try {
      const auto bal = check_balance(r, imposed_flow(r, info, ""));
      std::printf("balance: %s\n", balance_summary(bal).c_str());
    } catch (const densus::analysis::InputError& e) {
      std::printf("balance: not checked (%s)\n", e.what());
    }
  }
}

void run_profiles(const ProfilesArgs& a) {
  using namespace densus::analysis;
  const auto opt = options(a);
  ProfileRunInfo info;
  ProfileResult r;
  if (a.inputs.size() == 1 && !is_profile_file(a.inputs[0])) {
    AnalysisRun run(a.inputs[0], a.lammps_input, lammps_flow(a), a.save_run);
    r = compute_profiles(run.reader(), opt, info);
    run.annotate(info);
  } else {
    // several runs of one state point (or profile files of them): their average
    std::vector<ProfileInput> in(a.inputs.size());
    for (std::size_t k = 0; k < a.inputs.size(); ++k) {
      const auto& f = a.inputs[k];
      for (std::size_t j = 0; j < k; ++j)
        if (std::error_code ec; std::filesystem::equivalent(a.inputs[j], f, ec))
          throw InputError("profiles: " + f + " is given twice (averaging needs independent runs)");
      if (is_profile_file(f)) {
        read_profiles_h5(f, in[k].result, in[k].info);
        if (in[k].info.source.empty()) in[k].info.source = f;
      } else {
        AnalysisRun run(f, a.lammps_input, lammps_flow(a));
        in[k].result = compute_profiles(run.reader(), opt, in[k].info);
        run.annotate(in[k].info);
      }
      std::printf("%s: %s flow, %zu snapshots (t in [%g, %g])\n", f.c_str(),
                  in[k].info.flow.c_str(), in[k].info.n_frames, in[k].info.t_start,
                  in[k].info.t_end);
    }
    r = average_profiles(in, info);
  }
  std::string out = a.output;
  if (out.empty()) out = std::filesystem::path(a.inputs[0]).stem().string() + ".profiles.h5";
  write_profiles_h5(out, r, info);
  if (!a.csv.empty()) write_profiles_csv(a.csv, r);
  for (const auto& n : info.notes) std::cerr << "note: " << n << "\n";
  std::printf(
      "%s: %s flow, %zu of %zu snapshots (t in [%g, %g], start by %s), %zu bins of "
      "%g\n",
      info.averaged_from.empty() ? a.inputs[0].c_str() : info.source.c_str(), info.flow.c_str(),
      info.n_frames, info.n_snapshots_in_file, info.t_start, info.t_end,
      info.t_start_method.c_str(), r.geometry.nbins, r.geometry.width());
  print_summary(r, info);
  std::printf("wrote %s%s%s\n", out.c_str(), a.csv.empty() ? "" : " and ", a.csv.c_str());
}
}  // namespace

void setup_profiles(CLI::App& app) {
  auto args = std::make_shared<ProfilesArgs>();
  auto* sub = app.add_subcommand(
      "profiles",
      "Coarse-grain a run into y-profiles of phi, u_x, gammadot, du, sigma, P, mu, "
      "J, Theta_s (whole-box values for simple shear); several runs of one state point "
      "(e.g. seeds): their average");
  sub->add_option("run", args->inputs,
                  "densus run file (.h5); several run or profile files of one state point: "
                  "their average (errors: the larger of the block errors and the spread "
                  "between the runs)")
      ->required();
  densus::cli::add_output_option(sub, args->output, "output HDF5 (default: <run>.profiles.h5)");
  sub->add_option("--csv", args->csv, "also write the profiles as CSV to this file");
  sub->add_option("--bin-width", args->bin_width, "bin width in a (0 < w <= Ly; default 1)");
  args->delta_option = sub->add_option(
      "--delta", args->delta,
      "half-width of the window for the local mean velocity in du (0 < Delta < Ly/2; default "
      "0.1, or the in-run sums' own)");
  sub->add_option("--t-start", args->t_start,
                  "first time used (default: steady state by MSER-5 on P and mu)")
      ->check(densus::cli::number_in(0, 1e300, false, false, "a time >= 0"));
  sub->add_option("--t-end", args->t_end, "last time used (default: end of run)")
      ->check(densus::cli::number_in(0, 1e300, true, false, "a time > 0"));
  sub->add_option("--stride", args->stride, "use every n-th snapshot (default 1)")
      ->check(densus::cli::integer_in(1, 1000000000));
  sub->add_option("--pressure", args->pressure,
                  "P used in mu, J, Theta_s: uniform (box mean, the paper's) or local")
      ->check(CLI::IsMember({"uniform", "local"}));
  sub->add_option("--stress", args->stress,
                  "stress binning: centre (paper) or line (Irving-Kirkwood; needs pair forces)")
      ->check(CLI::IsMember({"centre", "line"}));
  sub->add_option("--particles", args->particles,
                  "auto, spheres, bodies (rods by centre of mass) or members (rods by member "
                  "sphere)")
      ->check(CLI::IsMember({"auto", "spheres", "bodies", "members"}));
  sub->add_option("--source", args->source,
                  "what is averaged: sums (the run's in-run profile sums), snapshots, or auto "
                  "(the sums when they hold more samples than the snapshots and the box is "
                  "fixed)")
      ->check(CLI::IsMember({"auto", "sums", "snapshots"}));
  // LAMMPS runs: a `dump custom` (plain or .gz) is recognised by its content
  sub->add_flag("--lammps", args->lammps_input,
                "read the inputs as LAMMPS dump custom files (default: recognised by content)");
  sub->add_option("--lammps-flow", args->lammps.flow,
                  "LAMMPS dump: imposed flow, simple_shear (shear) or sinusoidal (kolmogorov)")
      ->check(CLI::IsMember({"simple_shear", "shear", "sinusoidal", "kolmogorov"}));
  using densus::cli::number_in;
  sub->add_option("--shear-rate", args->lammps.shear_rate, "LAMMPS dump: shear rate (simple shear)")
      ->check(number_in(0, 1e6, true, false, "0 < shear rate <= 1e6"));
  sub->add_option("--kappa", args->lammps.kappa, "LAMMPS dump: amplitude of U_x (sinusoidal)")
      ->check(number_in(0, 1e6, true, false, "0 < kappa <= 1e6"));
  sub->add_option("--eta", args->lammps.eta, "LAMMPS dump: fluid viscosity (default 1)")
      ->check(number_in(0, 1e300, true, false, "a viscosity > 0"));
  sub->add_option("--mu-p", args->lammps.mu_p, "LAMMPS dump: friction coefficient (recorded)")
      ->check(number_in(0, 1e300, false, false, "a friction coefficient >= 0"));
  sub->add_option("--lammps-dt", args->lammps.dt,
                  "LAMMPS dump: time step, for dumps without ITEM: TIME (time = step x dt)")
      ->check(number_in(0, 1e300, true, false, "a time step > 0"));
  sub->add_option("--lammps-log", args->lammps_log,
                  "LAMMPS log: flow and shear rate from fix deform xy erate, the timestep, eta "
                  "from lubricate(/poly) (the options above take precedence)");
  sub->add_option("--lammps-stress", args->lammps.stress_compute,
                  "LAMMPS dump: ID of the compute stress/atom (default: the only c_ID[1..6])");
  sub->add_option("--lammps-velocity-shift", args->lammps.velocity_shift,
                  "LAMMPS dump: added to u_x (default -rate Ly/2 for simple shear: LAMMPS "
                  "streams rate (y - ylo), densus rate (y - Ly/2); 0 otherwise)");
  sub->add_flag("--lammps-remove-stresslet", args->lammps.remove_stresslet,
                "LAMMPS dump: take lubricate flagfld 1's one-body stresslet (10/3) pi eta rate "
                "a^3 out of each atom's xy stress (densus counts pair forces only)");
  sub->add_option("--save-run", args->save_run,
                  "LAMMPS dump: keep the converted densus run file under this name");
  sub->callback([args] { run_profiles(*args); });
}
