# Run table built from the config: every simulation is one entry, keyed "<system>/<run>".
# Run names carry their parameters so that result files are self-describing; each state point
# is run once per seed of engine.seeds, the seed the last part of the name:
#   H_phi0.560_s1            homogeneous simple shear (fit + collapse)
#   HJ_J1.00e-03_s1          homogeneous simple shear at imposed J (pressure-imposed)
#   IH_phi0.560_s1           sinusoidal driving (collapse)
#   KOL_phi0.580_k0.040_s1   held-out sinusoidal run (prediction only)
#   TH_phi0.560_k0.030_0.008_s1  held-out two-harmonic run (prediction only)
#   TAB_phi0.550_<file>_Ly60_s1  held-out run driven by a tabulated U(y) file (prediction only)
#   (KOL_ and TH_ names end in _Ly<Ly> where the run has its own box)
# A held-out run takes the training box unless it gives its own `box`.
# Fit and collapse take every seed's profiles; the predictions are compared with the profile
# averaged over the seeds (rule average: `densus-analyze profiles` of several profile files),
# keyed by the state point without the seed ("<system>/<point>", table POINTS).
import math
import sys
from pathlib import Path

from snakemake.utils import validate

validate(config, schema="../schemas/config.schema.yaml")

REPO = Path(workflow.basedir).parent
ANALYZE = str(REPO / config.get("analyze", "build/analysis/densus-analyze"))
PYTHON = config.get("python", "/usr/bin/python3")
PYTHONPATH = str(REPO / config.get("pythonpath", "build/python"))
SCRIPTS = Path(workflow.basedir) / "scripts"
sys.path.insert(0, str(SCRIPTS))
import cost_estimate  # noqa: E402  (workflow/scripts: the run-time, disk and interval estimates)
OUT = config.get("results", "results") + "/" + config["name"]
ENGINE = config["engine"]
ANALYSIS = config["analysis"]
for _w in ANALYSIS.get("weights_also", []):
    if _w not in ("paper", "optimum", "optimum-free"):
        raise ValueError(f"analysis.weights_also: {_w!r} is invalid: must be paper, optimum "
                         "or optimum-free")
if "seeds" in ENGINE and "seed" in ENGINE:
    raise ValueError("engine: give seeds (a list) or seed (one), not both")
SEEDS = [int(x) for x in ENGINE.get("seeds", [ENGINE.get("seed", 1)])]

SPHERE_VOLUME = 4.0 / 3.0 * math.pi
# Mean particle volume of the bidisperse spheres (radii 1 and 1.4, equal numbers), and the
# union volume of a rod of n_s spheres at spacing a (each extra sphere adds a sphere minus
# its lens with the neighbour, 5 pi / 12): only used for run-time estimates.
MEAN_SPHERE_VOLUME = SPHERE_VOLUME * (1 + 1.4**3) / 2


def _n_s(aspect_ratio):
    return int(round(2 * aspect_ratio - 1))


def _members(system, phi, volume):
    """Number of member spheres (the engine's unit of work) in a box of `volume`."""
    if system["particles"] == "rods":
        n_s = _n_s(system["aspect_ratio"])
        body = SPHERE_VOLUME + (n_s - 1) * (SPHERE_VOLUME - 5 * math.pi / 12)
        return phi * volume / body * n_s
    return phi * volume / MEAN_SPHERE_VOLUME


def _table_rate(path, ly):
    """Largest |dU/dy| of a tabulated periodic U(y) (CSV y,U) over its own points."""
    import csv

    with open(path, newline="") as f:
        rows = [(float(r["y"]), float(r["U"])) for r in csv.DictReader(f)]
    rows.append((rows[0][0] + ly, rows[0][1]))
    return max(abs(u1 - u0) / (y1 - y0) for (y0, u0), (y1, u1) in zip(rows, rows[1:]))


def _profile_path(p):
    """A `profile` of the config: absolute, or relative to the repository."""
    return str(p if Path(p).is_absolute() else REPO / p)


def _runs():
    runs = {}
    for sname, s in config["systems"].items():
        h = s["homogeneous"]
        n_s = _n_s(s["aspect_ratio"]) if s["particles"] == "rods" else 1
        size = (f"--shear-rate {h['shear_rate']} --n {h['n']} --aspect {' '.join(map(str, h['aspect']))}"
                + (f" --dt {h['dt']}" if h.get("dt") else ""))
        for phi in h.get("phi", []):
            runs[f"{sname}/H_phi{phi:.3f}"] = dict(
                system=sname, role="homogeneous", script="shear.py", phi=phi, args=size,
                strain=h["strain"], rate=h["shear_rate"], members=h["n"] * n_s)
        # Pressure-imposed points (docs/pressure_control.md): J = eta gammadot / P is imposed
        # through P = eta gammadot / J at the series' shear rate; phi_start is the packing.
        js = h.get("viscous_number", [])
        starts = h.get("phi_start", [])
        starts = starts if isinstance(starts, list) else [starts] * len(js)
        if len(starts) != len(js):
            raise ValueError(f"systems.{sname}.homogeneous: phi_start needs one value per "
                             f"viscous_number ({len(js)}), or one for all; got {len(starts)}")
        # max_pressure: near jamming the rate is lowered instead, gammadot = J max_pressure, so
        # that P stays where the contacts are stiff (docs/pressure_control.md, Limits).
        p_max = h.get("max_pressure", float("inf"))
        for j, phi0 in zip(js, starts):
            rate = min(h["shear_rate"], j * p_max)
            args = size.replace(f"--shear-rate {h['shear_rate']}", f"--shear-rate {rate:.6g}")
            runs[f"{sname}/HJ_J{j:.2e}"] = dict(
                system=sname, role="homogeneous", script="shear.py", phi=phi0,
                args=f"{args} --pressure {rate / j:.6g} --pressure-measure pressure",
                strain=h["strain"], rate=rate, members=h["n"] * n_s)
        ih = s["inhomogeneous"]
        box = " ".join(map(str, ih["box"]))
        vol = ih["box"][0] * ih["box"][1] * ih["box"][2]
        rate = 2 * math.pi * ih["kappa"] / ih["box"][1]
        for phi in ih["phi_bar"]:
            runs[f"{sname}/IH_phi{phi:.3f}"] = dict(
                system=sname, role="inhomogeneous", script="kolmogorov.py", phi=phi,
                args=f"--kappa {ih['kappa']} --box {box}", strain=ih["strain"], rate=rate,
                members=_members(s, phi, vol))
        unseen = s.get("unseen", {})
        def own_box(u):
            """(box words, box, volume, name suffix): the run's own box or the training box."""
            b = u.get("box", ih["box"])
            suffix = "" if "box" not in u or b == ih["box"] else f"_Ly{b[1]:g}"
            return " ".join(map(str, b)), b, b[0] * b[1] * b[2], suffix

        for u in unseen.get("kolmogorov", []):
            k = u.get("kappa", ih["kappa"])
            ubox, b, uvol, suffix = own_box(u)
            runs[f"{sname}/KOL_phi{u['phi_bar']:.3f}_k{k:.3f}{suffix}"] = dict(
                system=sname, role="unseen", script="kolmogorov.py", phi=u["phi_bar"],
                args=f"--kappa {k} --box {ubox}", strain=u.get("strain", ih["strain"]),
                rate=2 * math.pi * k / b[1], members=_members(s, u["phi_bar"], uvol),
                predict_nbins=u.get("predict_nbins"))
        for u in unseen.get("two_harmonic", []):
            k1, k2 = u["kappa1"], u["kappa2"]
            ubox, b, uvol, suffix = own_box(u)
            name = f"TH_phi{u['phi_bar']:.3f}_k{k1:.3f}_{k2:.3f}{suffix}"
            runs[f"{sname}/{name}"] = dict(
                system=sname, role="unseen", script="kolmogorov.py", phi=u["phi_bar"],
                args=f"--profile {OUT}/flows/{sname}/{name}.txt --box {ubox}",
                strain=u.get("strain", ih["strain"]),
                rate=2 * math.pi * (abs(k1) + 2 * abs(k2)) / b[1],
                members=_members(s, u["phi_bar"], uvol),
                two_harmonic=dict(kappa1=k1, kappa2=k2, ly=b[1]), flow_ly=b[1],
                predict_nbins=u.get("predict_nbins"))
        for u in unseen.get("profile", []):
            ubox, b, uvol, suffix = own_box(u)
            path = _profile_path(u["profile"])
            stem = "".join(c if c.isalnum() or c in "._-" else "_" for c in Path(path).stem)
            ly = f"_Ly{b[1]:g}"  # the period is the box's: in the name unless the file's says it
            name = f"TAB_phi{u['phi_bar']:.3f}_{stem}" + ("" if stem.endswith(ly[1:]) else ly)
            runs[f"{sname}/{name}"] = dict(
                system=sname, role="unseen", script="kolmogorov.py", phi=u["phi_bar"],
                args=f"--profile {OUT}/flows/{sname}/{name}.txt --box {ubox}",
                strain=u.get("strain", ih["strain"]), rate=_table_rate(path, b[1]),
                members=_members(s, u["phi_bar"], uvol), tabulated=dict(file=path, ly=b[1]),
                flow_ly=b[1], predict_nbins=u.get("predict_nbins"))
    seeded = {}
    for key, r in runs.items():
        for seed in SEEDS:
            seeded[f"{key}_s{seed}"] = dict(r, point=key, seed=seed)
    for r in seeded.values():
        s = config["systems"][r["system"]]
        material = f"--phi {r['phi']} --mu-p {s['mu_p']} --seed {r['seed']}"
        if s["particles"] == "rods":
            material += f" --rods --aspect-ratio {s['aspect_ratio']}"
        if not ENGINE.get("log_term", True):
            material += " --no-log-term"
        if ENGINE.get("integrator"):
            material += f" --integrator {ENGINE['integrator']}"
        r["args"] = (f"{material} {r['args']} --strain {r['strain']} --threads "
                     f"{ENGINE['threads_per_run']}{output_args(r)}")
    return seeded


# What a run writes (densus.output, docs/FILE_FORMAT.md), unless the config's `output` says
# otherwise: in-run profile sums, which the profiles are formed from, snapshots only every
# few strain units (configurations to look at, and the end state), float32 and compressed.
# Intervals in strain units, turned into steps with the run's largest shear rate and the
# integrator's dt estimate (an interval is then off by the ratio of the engine's dt to it).
OUTPUT = dict(dict(profile_strain=0.1, snapshot_strain=2.0, observable_strain=0.02,
                   precision="float32", compress=True), **config.get("output", {}))


def output_args(r):
    """The scene-script options of OUTPUT for run r (the in-run sums with the analysis' bins
    and du window, which the profiles rule must then use)."""
    dt = cost_estimate.time_step(ENGINE)

    def steps(strain):
        return max(1, int(round(strain / (r["rate"] * dt))))

    words = [f"--precision {OUTPUT['precision']}"]
    for name in ("snapshot", "observable"):
        if OUTPUT.get(f"{name}_strain"):
            words.append(f"--{name}-every {steps(OUTPUT[name + '_strain'])}")
    if OUTPUT.get("profile_strain"):
        delta = config["systems"][r["system"]].get("delta", ANALYSIS["delta"])
        words.append(f"--profile-every {steps(OUTPUT['profile_strain'])} --profile-bin-width "
                     f"{ANALYSIS['bin_width']} --profile-delta {delta}")
    else:
        words.append("--profile-every 0")
    if OUTPUT.get("compress"):
        words.append("--compress")
    return " " + " ".join(words)


# The profiles rule's source: the in-run sums when the runs write them (also for
# pressure-imposed runs, whose sparse snapshots the automatic choice would take).
PROFILE_SOURCE = "sums" if OUTPUT.get("profile_strain") else "snapshots"


RUNS = _runs()
# The study's cost from measured costs per step and per sample, at every parse (so
# `snakemake -n` shows it before anything runs).
print(cost_estimate.line(RUNS, config), file=sys.stderr)
# state points: one entry per point with its runs (one per seed), for averages and predictions
POINTS = {}
for _k, _r in RUNS.items():
    POINTS.setdefault(_r["point"], dict(_r, runs=[]))["runs"].append(_k)


def runs_of(system, *roles):
    return [k for k, r in RUNS.items() if r["system"] == system and r["role"] in roles]


def minutes(run):
    """Run-time estimate for schedulers: member spheres x steps x cost per particle-step."""
    r = RUNS[run]
    dt = ENGINE.get("dt_estimate", {}).get(ENGINE.get("integrator") or "explicit", 2.0e-4)
    steps = r["strain"] / (r["rate"] * dt)
    cost = ENGINE.get("seconds_per_particle_step", 3.0e-7)
    return int(math.ceil(1.5 * r["members"] * steps * cost / ENGINE["threads_per_run"] / 60)) + 5


def profiles_of(system, *roles):
    """Every seed's profile file of the runs of these roles."""
    return [f"{OUT}/profiles/{k}.h5" for k in runs_of(system, *roles)]


def points_of(system, *roles):
    return [k for k, r in POINTS.items() if r["system"] == system and r["role"] in roles]


def averages_of(system, *roles):
    """The seed-averaged profile file of every state point of these roles."""
    return [f"{OUT}/average/{k}.h5" for k in points_of(system, *roles)]
