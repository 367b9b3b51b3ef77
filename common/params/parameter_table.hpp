// Every run parameter, declared once: the /parameters attribute of a run file
// (docs/FILE_FORMAT.md), the command-line option that sets it, its default, unit, allowed
// range, help text and whether --resume may change it.
//
// Why a C++ header: the analysis (C++, no Python) and the scene scripts (Python) both need
// the names and defaults, and a constexpr table is checked by the compiler (a name read by
// the analysis that is not declared, or a name declared twice, does not build). Python sees
// it through the bindings (densus.RUN_PARAMETERS, python/export_parameters.cpp); from it
// python/densus/parameters.py makes the scripts' argparse options, the range checks, the
// check of the names a scene writes and the resume check's option names.
//
// Units: a = eta = rho = 1 (SPEC §1); "time" is rho a^2 / eta, "stress" eta^2 / (rho a^2).
// The order matters: the resume check names the first differing parameter in this order, so
// the options a user sets come first.
#pragma once

#include <cstddef>
#include <limits>
#include <string_view>

#include "params/model.hpp"

namespace densus::params {

enum class Type { real, integer, flag, text, list };

inline constexpr double none = std::numeric_limits<double>::quiet_NaN();
inline constexpr double inf = std::numeric_limits<double>::infinity();

struct Parameter {
  std::string_view name;   // the /parameters attribute
  Type type = Type::real;  // flags are stored as int64 0/1, integers as int64
  // The command-line option that sets it ("--mu-p"), what else sets it ("--n/--box",
  // "scene script"), or "" for a value the run only records (derived or fixed).
  std::string_view option = "";
  // Scripts whose argparse has the option: "common" (cli.add_common_arguments), "shear",
  // "kolmogorov" (space-separated); "" when no script generates it.
  std::string_view scripts = "";
  double default_value = none;         // the option's (or API's) default; none: no fixed default
  std::string_view default_text = "";  // default of a text parameter
  // What a reader assumes for a file without the attribute (older or foreign run files).
  double absent = none;
  std::string_view absent_text = "";
  std::string_view unit = "";  // "" dimensionless
  // Allowed range [lo, hi] (open ends with lo_open / hi_open); reals must be finite.
  double lo = -inf, hi = inf;
  bool lo_open = false, hi_open = false;
  std::string_view allowed = "";  // the range in the words of the error message
  std::string_view choices = "";  // text parameters: the allowed values, space-separated
  // Help of the option; {default:g}, {max_packing_phi:.3f}, ... are filled in by Python.
  std::string_view help = "";
  bool may_differ_on_resume = false;
};

inline constexpr Parameter table[] = {
    // ---- set by the scene script and its options ----
    {.name = "flow",
     .type = Type::text,
     .option = "scene script",
     .absent_text = "unknown",
     .allowed = "one of simple_shear, sinusoidal, tabulated, couette, channel, tabulated_walls",
     .choices = "simple_shear sinusoidal tabulated couette channel tabulated_walls",
     .help = "imposed flow: simple_shear (shear.py), sinusoidal or tabulated (kolmogorov.py), "
             "couette, channel or tabulated_walls (kolmogorov.py --walls)"},
    {.name = "phi_target",
     .option = "--phi",
     .scripts = "common",
     .default_value = 0.55,
     .help = "(mean) volume fraction: spheres (0, {max_packing_phi:.3f}]; rods (0, 0.70], "
             "above {max_rod_packing_phi:.2f} started by compression under shear"},
    {.name = "mu_p",
     .option = "--mu-p",
     .scripts = "common",
     .lo = 0,
     .allowed = "a finite number >= 0",
     .help = "interparticle friction >= 0 (default 0.2 for spheres, 0 for rods)"},
    {.name = "shear_rate",
     .option = "--shear-rate",
     .scripts = "shear",
     .unit = "1/time",
     .lo = 0,
     .lo_open = true,
     .allowed = "a finite number > 0",
     .help = "gammadot > 0 (St = gammadot a^2; default 0.01)"},
    {.name = "kappa",
     .option = "--kappa",
     .scripts = "kolmogorov",
     .default_value = 0.03,
     .unit = "a/time",
     .lo = 0,
     .lo_open = true,
     .allowed = "a finite number > 0",
     .help = "amplitude of U_x > 0"},
    {.name = "walls",
     .type = Type::text,
     .option = "--walls",
     .scripts = "kolmogorov",
     .default_text = "none",
     .absent_text = "none",
     .allowed = "one of none, couette, channel, tabulated",
     .choices = "none couette channel tabulated",
     .help = "rough walls of frozen particles (docs/walls.md): couette (walls at -+V), "
             "channel (walls at rest, Poiseuille drag) or tabulated (U_x across the gap from "
             "--profile); none (default): periodic flow"},
    {.name = "gap",
     .option = "--gap",
     .scripts = "kolmogorov",
     .unit = "a",
     .lo = 0,
     .lo_open = true,
     .allowed = "a finite number > 0",
     .help = "--walls: distance between the wall planes (sets Ly = gap + 2 wall thickness; "
             "default: from --box LY)"},
    {.name = "wall_thickness",
     .option = "--wall-thickness",
     .scripts = "kolmogorov",
     .default_value = 4.2,
     .unit = "a",
     .lo = 2.8,
     .allowed = "a finite number >= 2.8 (two large radii)",
     .help = "--walls: thickness of each wall's layer of particle centres (default {default:g} "
             "= three large radii; at least two)"},
    {.name = "wall_speed",
     .option = "--wall-speed",
     .scripts = "kolmogorov",
     .default_value = 0.1,
     .unit = "a/time",
     .lo = 0,
     .lo_open = true,
     .allowed = "a finite number > 0",
     .help = "--walls couette: speed V of the walls (bottom -V, top +V; default {default:g})"},
    {.name = "u_max",
     .option = "--u-max",
     .scripts = "kolmogorov",
     .default_value = 0.1,
     .unit = "a/time",
     .lo = 0,
     .lo_open = true,
     .allowed = "a finite number > 0",
     .help = "--walls channel: centre-line speed of the Poiseuille drag profile (default "
             "{default:g})"},
    {.name = "seed",
     .type = Type::integer,
     .option = "--seed",
     .scripts = "common",
     .default_value = 1,
     .lo = 0,
     .hi = 18446744073709551616.0,
     .hi_open = true,
     .allowed = "in [0, 2^64)",
     .help = "seed of the random packing"},
    {.name = "rods",
     .type = Type::flag,
     .option = "--rods",
     .scripts = "common",
     .default_value = 0,
     .absent = 0,
     .help = "rigid rods of --aspect-ratio instead of bidisperse spheres (SPEC 3.4)"},
    {.name = "aspect_ratio",
     .option = "--aspect-ratio",
     .scripts = "common",
     .default_value = 2.0,
     .help = "rod aspect ratio with --rods: 1.5, 2, 3, ... (n_s = 2 AR - 1 spheres at "
             "spacing a)"},
    // recorded as log_term; the option switches it off
    {.name = "log_term",
     .type = Type::flag,
     .option = "--no-log-term",
     .scripts = "common",
     .default_value = 1,
     .absent = 1,
     .help = "switch the log shear lubrication off"},
    {.name = "ambient_strain",
     .type = Type::flag,
     .option = "--ambient-strain",
     .scripts = "common",
     .default_value = 0,
     .absent = 0,
     .help = "squeeze on v_n - h n.E.n (LAMMPS lubricate/poly's form); default: v_n"},
    {.name = "integrator",
     .type = Type::text,
     .option = "--integrator",
     .scripts = "common",
     .default_text = "implicit",
     .allowed = "one of implicit, shardlow, explicit",
     .choices = "implicit shardlow explicit",
     .help = "squeeze lubrication: implicit (default; backward Euler pair by pair), shardlow "
             "(exact pairwise splitting) or explicit (dt ~6x smaller)"},
    {.name = "Lx", .option = "--n/--box", .unit = "a", .help = "box edge along x"},
    {.name = "Ly", .option = "--n/--box", .unit = "a", .help = "box edge along y (gradient)"},
    {.name = "Lz", .option = "--n/--box", .unit = "a", .help = "box edge along z"},
    {.name = "dt",
     .option = "--dt",
     .scripts = "common",
     .unit = "time",
     .help = "override the automatic time step"},
    {.name = "snapshot_every",
     .type = Type::integer,
     .option = "--snapshot-every",
     .scripts = "common",
     .unit = "steps",
     .lo = 1,
     .allowed = ">= 1 (steps)",
     .help = "steps between particle snapshots (default: 0.01 strain)"},
    {.name = "observable_every",
     .type = Type::integer,
     .option = "--observable-every",
     .scripts = "common",
     .unit = "steps",
     .lo = 1,
     .allowed = ">= 1 (steps)",
     .help = "steps between observables (default: snapshot interval / 10, at most 0.001 "
             "strain)"},
    // in-run coarse-graining (engine/io/profile_sampler.hpp): fixed for the run, so --resume
    // must keep them
    {.name = "profile_every",
     .type = Type::integer,
     .option = "--profile-every",
     .scripts = "common",
     .absent = 0,
     .unit = "steps",
     .lo = 0,
     .allowed = ">= 0 (steps; 0 = no in-run profile sums)",
     .help = "steps between in-run profile sums (/observables/profile_sums; default: 0.01 "
             "strain, the default snapshot interval whatever --snapshot-every is; 0 = none)"},
    {.name = "profile_bin_width",
     .option = "--profile-bin-width",
     .scripts = "common",
     .default_value = 1.0,
     .unit = "a",
     .lo = 0,
     .lo_open = true,
     .allowed = "in (0, Ly] (a)",
     .help = "bin width of the in-run profile sums (default {default:g}; the analysis can "
             "merge whole bins afterwards, not split them)"},
    {.name = "profile_delta",
     .option = "--profile-delta",
     .scripts = "common",
     .default_value = 0.1,
     .unit = "a",
     .lo = 0,
     .lo_open = true,
     .allowed = "in (0, Ly/2) (a)",
     .help = "du window half-width of the in-run profile sums (SPEC §6; default {default:g}); "
             "the analysis must use the same"},
    {.name = "precision",
     .type = Type::text,
     .option = "--precision",
     .scripts = "common",
     .default_text = "float64",
     .absent_text = "float64",
     .allowed = "one of float32, float64",
     .choices = "float32 float64",
     .help = "floating-point type of the per-particle snapshot series (default float64; "
             "float32 halves them, ~7 digits)"},
    {.name = "pressure_target",
     .option = "--pressure",
     .scripts = "shear",
     .unit = "stress",
     .help = "imposed -sigma_yy > 0 (or P with --pressure-measure pressure)"},
    {.name = "viscous_number_target",
     .option = "--viscous-number",
     .scripts = "shear",
     .lo = 1e-6,
     .hi = 1.0,
     .allowed = "in [1e-06, 1] (J = eta gammadot / P)",
     .help = "J in [1e-6, 1] with --pressure: sets the shear rate J P / eta"},
    {.name = "pressure_measure",
     .type = Type::text,
     .option = "--pressure-measure",
     .scripts = "shear",
     .default_text = "normal_stress",
     .allowed = "one of normal_stress, pressure",
     .choices = "normal_stress pressure",
     .help = "the stress held at --pressure: -sigma_yy (default) or P = -tr(sigma)/3"},
    {.name = "barostat_strain",
     .option = "--barostat-strain",
     .scripts = "shear",
     .default_value = 1.0,
     .lo = 0,
     .hi = 1000.0,
     .lo_open = true,
     .allowed = "in (0, 1000] (strain units)",
     .help = "relaxation strain of the pressure loop (default {default:g})"},
    // ---- options that --resume may change: how long to run, how often to checkpoint,
    // where particles sit in memory (the physics is the same) ----
    {.name = "sort_every",
     .type = Type::integer,
     .option = "--sort-every",
     .scripts = "common",
     .default_value = 1000,
     .unit = "steps",
     .lo = 0,
     .allowed = ">= 0 (steps; 0 = never sort)",
     .help = "steps between spatial sorts of the particles in memory (speed only; 0 = never; "
             "default {default:g})",
     .may_differ_on_resume = true},
    {.name = "checkpoint_every",
     .type = Type::integer,
     .option = "--checkpoint-every",
     .scripts = "common",
     .unit = "steps",
     .lo = 1,
     .allowed = ">= 1 (steps)",
     .help = "steps between checkpoints (default: 10 snapshot intervals, at most 0.1 strain)",
     .may_differ_on_resume = true},
    // the default is the script's (shear.py 2, kolmogorov.py 5)
    {.name = "total_strain",
     .option = "--strain",
     .scripts = "shear kolmogorov",
     .lo = 0,
     .lo_open = true,
     .allowed = "a finite number > 0",
     .help = "total strain (max shear rate x time) > 0",
     .may_differ_on_resume = true},
    // ---- model constants (Python API arguments, recorded) ----
    {.name = "k_n",
     .default_value = model::contact_stiffness,
     .unit = "stress a",
     .lo = 0,
     .lo_open = true,
     .allowed = "finite and > 0",
     .help = "normal contact stiffness (force per overlap)"},
    {.name = "k_t",
     .default_value = model::contact_stiffness,
     .unit = "stress a",
     .lo = 0,
     .allowed = "finite and >= 0",
     .help = "tangential contact stiffness"},
    {.name = "h_c", .default_value = 1e-3, .unit = "a", .help = "lubrication cut-off gap"},
    {.name = "h_out", .default_value = 0.5, .unit = "a", .help = "lubrication outer gap"},
    {.name = "skin", .default_value = 0.3, .unit = "a", .help = "neighbour list skin"},
    {.name = "radius_small",
     .default_value = model::radius_small,
     .absent = model::radius_small,
     .unit = "a",
     .help = "small radius (the length unit)"},
    // rods: their member spheres' radius, 1
    {.name = "radius_large",
     .default_value = model::radius_small * model::size_ratio,
     .unit = "a",
     .help = "large radius of the bidisperse spheres (rods: 1)"},
    {.name = "eta", .default_value = 1.0, .absent = 1.0, .help = "liquid viscosity"},
    {.name = "rho", .default_value = 1.0, .absent = 1.0, .help = "particle density"},
    // ---- derived, recorded only ----
    {.name = "phi", .help = "volume fraction of the packing (as made)"},
    {.name = "n_particles", .type = Type::integer, .help = "number of spheres"},
    {.name = "n_bodies", .type = Type::integer, .help = "rods: number of rods"},
    {.name = "n_s", .type = Type::integer, .help = "rods: spheres per rod"},
    {.name = "spacing", .unit = "a", .help = "rods: spacing of a rod's spheres"},
    {.name = "dt_limit_contact", .unit = "time", .help = "time-step limit of the contacts"},
    {.name = "dt_limit_lubrication", .unit = "time", .help = "time-step limit of the lubrication"},
    {.name = "dt_limit_drag", .unit = "time", .help = "time-step limit of the Stokes drag"},
    {.name = "dt_limiting", .type = Type::text, .help = "which limit sets the time step"},
    {.name = "packing_min_gap", .unit = "a", .help = "smallest gap of the initial packing"},
    {.name = "max_shear_rate", .unit = "1/time", .help = "largest shear rate of the flow"},
    {.name = "y_bottom", .unit = "a", .help = "--walls: plane of the bottom wall (gap above it)"},
    {.name = "y_top", .unit = "a", .help = "--walls: plane of the top wall (gap below it)"},
    {.name = "n_wall_bottom",
     .type = Type::integer,
     .help = "--walls: particles of the bottom wall"},
    {.name = "n_wall_top", .type = Type::integer, .help = "--walls: particles of the top wall"},
    {.name = "phi_gap", .help = "--walls: solid volume fraction of the suspension in the gap"},
    {.name = "pressure_control",
     .type = Type::flag,
     .absent = 0,
     .help = "pressure-imposed run (--pressure)"},
    {.name = "barostat_stiffness", .help = "gain of the pressure loop at the run's J"},
    {.name = "total_steps",
     .type = Type::integer,
     .unit = "steps",
     .help = "steps of the run (from --strain)",
     .may_differ_on_resume = true},
    {.name = "command",
     .type = Type::text,
     .help = "the command line",
     .may_differ_on_resume = true},
    {.name = "engines",
     .type = Type::list,
     .help = "the scene's engines, in order",
     .may_differ_on_resume = true},
    // ---- written by other producers of run files ----
    {.name = "source",
     .type = Type::text,
     .help = "densus-analyze's LAMMPS converter: the dump file read"},
    {.name = "source_format",
     .type = Type::text,
     .help = "densus-analyze's LAMMPS converter: the dump's format"},
    {.name = "contact", .type = Type::text, .help = "yade-pkg: YADE's contact law"},
    {.name = "hydrodynamics", .type = Type::text, .help = "yade-pkg: the hydrodynamic engine"},
};

inline constexpr std::size_t size = sizeof(table) / sizeof(table[0]);

consteval bool names_unique() {
  for (std::size_t i = 0; i < size; ++i)
    for (std::size_t j = i + 1; j < size; ++j)
      if (table[i].name == table[j].name) return false;
  return true;
}
static_assert(names_unique(), "a run parameter is declared twice in params::table");

// The declaration of `name`, nullptr if it is not declared (for names known at run time).
constexpr const Parameter* lookup(std::string_view name) {
  for (const auto& p : table)
    if (p.name == name) return &p;
  return nullptr;
}

// The declaration of `name`; a name not in the table does not compile (no constant result).
consteval const Parameter& find(std::string_view name) {
  for (const auto& p : table)
    if (p.name == name) return p;
  throw "run parameter not declared in params::table";
}

}  // namespace densus::params
