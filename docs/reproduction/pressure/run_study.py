#!/usr/bin/env python3
"""Runs the pressure-imposed study (docs/reproduction/pressure/README.md): the side-by-side
check against volume-imposed shear and the J series down to jamming, with squeeze-only
lubrication (--no-log-term) as the small study whose volume-imposed points it is compared
with. Resumable: a finished run is skipped, an interrupted one continues from its checkpoint.

    /usr/bin/python3 docs/reproduction/pressure/run_study.py --runs /work/studies/pressure \
        [--part equivalence|jseries|all] [--jobs 2]
"""
import argparse
import concurrent.futures as cf
import json
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))
SHEAR = os.path.join(ROOT, "scripts", "shear.py")
RATE = 0.01
# Imposed P at most this: near jamming the force chains carry several times the mean stress,
# and at P = 100 (J = 1e-4 at rate 0.01) pairs reached the 0.1 a' overlap limit (k_n = 7000).
# Below J = RATE / P_MAX the shear rate is lowered instead, gammadot = J P_MAX (rate
# independence: only J matters, SPEC §1).
# At mu_p 0.5, P = 10 still took pairs to 0.1 a' (the frictional network jams transiently at
# twice the target before the loop expands the box): 4 there, about the volume-imposed
# series' largest P.
P_MAX = {0.2: 10.0, 0.5: 4.0}
J_GRID = [10 ** (-k / 2) for k in range(2, 9)]  # 1e-1 ... 1e-4, 7 points
# Starting packings: phi = phi_J - B J^beta of the small study's volume-imposed fits
# (docs/reproduction/spheres_mup0.*/report.md), 0.005 below, so that the loop compresses.
START = {0.2: (0.6218, 0.2266, 0.361), 0.5: (0.6007, 0.2046, 0.345)}
EQUIV_PHI = [0.55, 0.58]
SEEDS = [1, 2]


def done(path):
    if not os.path.exists(path) or os.path.exists(path + ".checkpoint.h5.tmp"):
        return False
    try:
        with h5py.File(path, "r") as f:
            obs = f["observables/strain/value"]
            return len(obs) > 0 and obs[-1] >= f["parameters"].attrs["total_strain"] - 1e-9
    except (OSError, KeyError):
        return False


def run(args, out, log):
    if done(out):
        return out
    cmd = [sys.executable, SHEAR, *args, "--threads", "1", "--out", out]
    if os.path.exists(out + ".checkpoint.h5"):
        cmd.append("--resume")
    with open(log, "a") as fo:
        fo.write(" ".join(cmd) + "\n")
        fo.flush()
        if subprocess.run(cmd, stdout=fo, stderr=fo).returncode != 0:
            # A blow-up or a killed run: the others go on; the log has its message.
            fo.write(f"FAILED: {out}\n")
            return None
    return out


def measured_normal_stress(paths, start_strain):
    """Mean -sigma_yy over the steady window of the volume-imposed runs (both seeds)."""
    vals = []
    for p in paths:
        with h5py.File(p, "r") as f:
            s = f["observables/stress/value"][:, 1, 1]
            g = f["observables/strain/value"][...]
            vals.append(-np.mean(s[g >= start_strain]))
    return float(np.mean(vals))


def equivalence(runs, pool, log):
    vol = {}
    futs = []
    for phi in EQUIV_PHI:
        for seed in SEEDS:
            out = os.path.join(runs, f"V_phi{phi:.3f}_s{seed}.h5")
            args = ["--phi", f"{phi}", "--mu-p", "0.2", "--n", "1000", "--seed", str(seed),
                    "--shear-rate", str(RATE), "--strain", "10", "--no-log-term", "--quiet"]
            futs.append(pool.submit(run, args, out, log))
            vol.setdefault(phi, []).append(out)
    for f in futs:
        f.result()
    futs = []
    targets = {}
    for phi in EQUIV_PHI:
        target = measured_normal_stress(vol[phi], 3.0)
        targets[phi] = target
        for seed in SEEDS:
            out = os.path.join(runs, f"P_phi{phi:.3f}_s{seed}.h5")
            args = ["--phi", f"{phi}", "--mu-p", "0.2", "--n", "1000", "--seed", str(seed),
                    "--shear-rate", str(RATE), "--pressure", f"{target:.6g}", "--strain", "12",
                    "--no-log-term",
                    "--quiet"]
            futs.append(pool.submit(run, args, out, log))
    for f in futs:
        f.result()
    with open(os.path.join(runs, "equivalence_targets.json"), "w") as fo:
        json.dump({f"{k:.3f}": v for k, v in targets.items()}, fo, indent=1)


def jseries(runs, pool, log):
    futs = []
    for mu_p, (phi_j, b, beta) in START.items():
        for j in J_GRID:
            phi0 = phi_j - b * j ** beta - 0.005
            rate = min(RATE, j * P_MAX[mu_p])
            for seed in SEEDS:
                out = os.path.join(runs, f"J_mup{mu_p}_J{j:.3g}_s{seed}.h5")
                args = ["--phi", f"{phi0:.4f}", "--mu-p", str(mu_p), "--n", "300",
                        "--aspect", "1", "2", "1", "--seed", str(seed),
                        "--shear-rate", f"{rate:.6g}", "--pressure", f"{rate / j:.6g}",
                        "--pressure-measure", "pressure", "--strain", "12", "--no-log-term",
                        "--quiet"]
                futs.append(pool.submit(run, args, out, log))
    for f in futs:
        f.result()


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--runs", required=True, help="folder for the run files (large)")
    ap.add_argument("--part", default="all", choices=("equivalence", "jseries", "all"))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    os.makedirs(a.runs, exist_ok=True)
    log = os.path.join(a.runs, "study.log")
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        if a.part in ("jseries", "all"):
            jseries(a.runs, pool, log)
        if a.part in ("equivalence", "all"):
            equivalence(a.runs, pool, log)
    print("done:", a.runs)


if __name__ == "__main__":
    main()
