// `densus-analyze profiles RUN.h5`: coarse-grained y-profiles (SPEC §6) into an HDF5 file.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "profile_io.hpp"
#include "profiles.hpp"
#include "run_reader.hpp"

namespace {
struct ProfilesArgs {
  std::string input, output, csv, pressure = "uniform", stress = "centre", particles = "auto";
  double bin_width = 1.0, delta = 0.1, t_start = std::nan(""), t_end = INFINITY;
  std::size_t stride = 1;
};

void run_profiles(const ProfilesArgs& a) {
  using namespace densus::analysis;
  RunReader run(a.input);
  ProfileOptions opt;
  opt.bin_width = a.bin_width;
  opt.delta = a.delta;
  if (std::isfinite(a.t_start)) opt.t_start = a.t_start;
  opt.t_end = a.t_end;
  opt.stride = a.stride;
  opt.pressure = a.pressure == "local" ? PressureMode::local : PressureMode::uniform;
  opt.stress = a.stress == "line" ? StressBinning::line : StressBinning::centre;
  opt.particles = a.particles == "spheres"   ? ParticleMode::spheres
                  : a.particles == "bodies"  ? ParticleMode::bodies
                  : a.particles == "members" ? ParticleMode::members
                                             : ParticleMode::automatic;
  ProfileRunInfo info;
  const auto r = compute_profiles(run, opt, info);
  std::string out = a.output;
  if (out.empty()) out = std::filesystem::path(a.input).stem().string() + ".profiles.h5";
  write_profiles_h5(out, r, info);
  if (!a.csv.empty()) write_profiles_csv(a.csv, r);
  for (const auto& n : info.notes) std::cerr << "note: " << n << "\n";
  std::printf(
      "%s: %s flow, %zu of %zu snapshots (t in [%g, %g], start by %s), %zu bins of "
      "%g\n",
      a.input.c_str(), info.flow.c_str(), info.n_frames, info.n_snapshots_in_file, info.t_start,
      info.t_end, info.t_start_method.c_str(), r.geometry.nbins, r.geometry.width());
  const auto& b = r.box;
  std::printf("box: phi = %.5f  P = %.5g +- %.2g  mu = %.5g +- %.2g  Theta_s = %.4g +- %.2g", b.phi,
              b.P, b.P_err, b.mu, b.mu_err, b.theta, b.theta_err);
  if (std::isfinite(b.J)) std::printf("  J = %.5g +- %.2g", b.J, b.J_err);
  std::printf("\nwrote %s%s%s\n", out.c_str(), a.csv.empty() ? "" : " and ", a.csv.c_str());
}
}  // namespace

void setup_profiles(CLI::App& app) {
  auto args = std::make_shared<ProfilesArgs>();
  auto* sub = app.add_subcommand(
      "profiles",
      "Coarse-grain a run into y-profiles of phi, u_x, gammadot, du, sigma, P, mu, "
      "J, Theta_s (whole-box values for simple shear)");
  sub->add_option("run", args->input, "densus run file (.h5)")->required();
  sub->add_option("-o,--output", args->output, "output HDF5 (default: <run>.profiles.h5)");
  sub->add_option("--csv", args->csv, "also write the profiles as CSV to this file");
  sub->add_option("--bin-width", args->bin_width, "bin width in a (0 < w <= Ly; default 1)");
  sub->add_option("--delta", args->delta,
                  "half-width of the window for the local mean velocity in du (0 < Delta < "
                  "Ly/2; default 0.1)");
  sub->add_option("--t-start", args->t_start,
                  "first time used (default: steady state by MSER-5 on P and mu)");
  sub->add_option("--t-end", args->t_end, "last time used (default: end of run)");
  sub->add_option("--stride", args->stride, "use every n-th snapshot (default 1)")
      ->check(CLI::PositiveNumber);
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
  sub->callback([args] { run_profiles(*args); });
}
