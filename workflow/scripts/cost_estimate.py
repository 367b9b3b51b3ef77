"""Estimated CPU time and disk of a study from its run table (workflow/rules/common.smk RUNS)
and measured costs: the Snakefile prints it when it is parsed (`snakemake -n` included), and
a config's header states it (tests/workflow: the two agree).

CPU: member spheres x steps x seconds per member-step (engine.seconds_per_particle_step, rod
members engine.seconds_per_rod_member_step or 1.86x that, the ratio measured on the small
study). Disk: the run files (checkpoints not counted: one per run, removed with the work
folder), from bytes per sample measured on a 281-sphere Kolmogorov run (docs/FILE_FORMAT.md):
per particle-snapshot by precision and compression, per observable sample, and per in-run
sum sample (14 nbins + 14 float64 and its step and time per series).
"""
import math
import re

# bytes per particle-snapshot of /particles/all (+ bodies, scaled by their share of values)
SNAPSHOT_BYTES = {("float64", False): 230.0, ("float64", True): 187.0,
                  ("float32", False): 120.0, ("float32", True): 94.0}
OBSERVABLE_BYTES = 432.0  # the ten /observables series, step and time included
SERIES_OVERHEAD = 16.0  # step (int64) and time (float64) of a sample
ROD_MEMBER_COST = 1.86  # rod member-step / sphere-step (1.3e-6 / 7.0e-7)
# values per body over values per sphere in a snapshot (position, image, orientation,
# velocity, angular velocity, stress: 25; position, image, velocity, angular velocity,
# stress, stress contact: 36)
BODY_SHARE = 25.0 / 36.0


# engine.dt_estimate's defaults (the engine picks dt; these are its automatic ones)
DT_ESTIMATE = {"explicit": 2.0e-4, "implicit": 4.89e-3, "shardlow": 1.22e-3}


def time_step(engine):
    """The dt estimate of the config's integrator (none given: the scene scripts' default,
    implicit)."""
    dt = dict(DT_ESTIMATE, **(engine.get("dt_estimate") or {}))
    return dt[engine.get("integrator") or "implicit"]


def _interval(args, option, default):
    m = re.search(rf"{option} (\d+)", args)
    return int(m.group(1)) if m else default


def _ly(run, rods):
    """Ly of a run: its --box, else the homogeneous box of --n spheres at phi in --aspect."""
    m = re.search(r"--box (\S+) (\S+) (\S+)", run["args"])
    if m:
        return float(m.group(2))
    aspect = [float(x) for x in re.search(r"--aspect (\S+) (\S+) (\S+)", run["args"]).groups()]
    # bidisperse spheres (radii 1 and 1.4 in equal numbers); rods: members as unit spheres
    mean = 1.0 if rods else (1 + 1.4**3) / 2
    volume = run["members"] * 4.0 / 3.0 * math.pi * mean / run["phi"]
    return aspect[1] * (volume / (aspect[0] * aspect[1] * aspect[2])) ** (1.0 / 3.0)


def run_cost(run, engine, n_s):
    """(CPU seconds, bytes) of one run; n_s: spheres per rod (0: spheres)."""
    rods = n_s > 0
    dt = time_step(engine)
    steps = run["strain"] / (run["rate"] * dt)
    sphere_cost = engine.get("seconds_per_particle_step", 3.0e-7)
    cost = engine.get("seconds_per_rod_member_step", ROD_MEMBER_COST * sphere_cost) if rods \
        else sphere_cost
    cpu = run["members"] * steps * cost
    args = run["args"]
    per_strain = 1.0 / (run["rate"] * dt)
    snap_every = _interval(args, "--snapshot-every", max(1, round(0.01 * per_strain)))
    obs_every = _interval(args, "--observable-every",
                          min(max(1, snap_every // 10), max(1, round(0.001 * per_strain))))
    prof_every = _interval(args, "--profile-every", max(1, round(0.01 * per_strain)))
    precision = "float32" if "--precision float32" in args else "float64"
    per_particle = SNAPSHOT_BYTES[(precision, "--compress" in args)]
    particles = run["members"] * (1 + (BODY_SHARE / n_s if rods else 0))
    size = (steps / snap_every + 2) * particles * per_particle
    size += (steps / obs_every + 2) * OBSERVABLE_BYTES
    if prof_every > 0:
        nbins = max(1, round(_ly(run, rods) / float(
            re.search(r"--profile-bin-width (\S+)", args).group(1)
            if "--profile-bin-width" in args else 1.0)))
        row = (14 * nbins + 14) * 8 + 5 * SERIES_OVERHEAD
        size += (steps / prof_every + 2) * row * (2 if rods else 1)
    return cpu, size


def estimate(runs, config):
    """(CPU-hours, GB of run files) of every run of the table."""
    cpu = size = 0.0
    for r in runs.values():
        system = config["systems"][r["system"]]
        n_s = round(2 * system["aspect_ratio"] - 1) if system["particles"] == "rods" else 0
        c, s = run_cost(r, config["engine"], n_s)
        cpu += c
        size += s
    return cpu / 3600.0, size / 1e9


def line(runs, config):
    cpu, gb = estimate(runs, config)
    return (f"estimate: {len(runs)} runs, {cpu:.3g} CPU-hours, {gb:.3g} GB of run files "
            "(measured costs: workflow/scripts/cost_estimate.py)")
