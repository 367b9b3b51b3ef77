#!/usr/bin/env python3
"""The collapse inputs and held-out profiles of the reduced-scale study, from state_points.csv.

Writes, per system, <system>_points.csv: the training state points of every seed (homogeneous
whole-box points as set 0, each inhomogeneous run's bins as its own set, phi by slab overlap,
|mu|), the table `densus-analyze collapse` read for results/collapse/<system>.json; and, with
--heldout DIR, each unseen run's seed average (mean of the two seeds' bins, errors combined as
for a mean of independent values) as a minimal profile file (balance_runs.write_profile) that
`predict --measured` reads (phi_bar: the mean overlap phi), with the two-harmonic flow as DIR/<system>_<run>_flow.csv.
    /usr/bin/python3 docs/reproduction/relations/make_inputs.py --out docs/reproduction/relations \
        --heldout /tmp/heldout
"""
import argparse
import collections
import csv
import math
import os
import sys

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import balance_runs  # noqa: E402

POINT_COLUMNS = ["phi", "J", "mu", "Theta_s", "phi_err", "J_err", "mu_err", "Theta_s_err", "kind",
                 "set"]


def points_rows(rows):
    """The collapse table of one system: homogeneous points first (set 0), then each IH run."""
    out, sets = [], {}
    for r in rows:
        if r["role"] == "homogeneous":
            out.append([r["phi"], r["J"], str(abs(float(r["mu"]))), r["Theta_s"], "1e-06",
                        r["J_err"], r["mu_err"], r["Theta_s_err"], "H", "0"])
    for r in rows:
        if r["role"] == "inhomogeneous":
            s = sets.setdefault(r["run"], len(sets) + 1)
            out.append([r["phi_overlap"], r["J"], str(abs(float(r["mu"]))), r["Theta_s"],
                        r["phi_overlap_err"], r["J_err"], r["mu_err"], r["Theta_s_err"], "IH",
                        str(s)])
    return out


def seed_average(seeds):
    """Bin-by-bin mean of the seeds' rows; errors as for a mean of independent values."""
    n = len(seeds)
    out = []
    for b in range(len(seeds[0])):
        r = dict(seeds[0][b])
        for k in r:
            if k in ("system", "run", "role", "kind") or r[k] == "":
                continue
            vals = [float(s[b][k]) for s in seeds]
            if k.endswith("_err"):
                r[k] = repr(math.sqrt(sum(v * v for v in vals)) / n)
            else:
                r[k] = repr(sum(vals) / n)
        out.append(r)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="folder for <system>_points.csv")
    ap.add_argument("--heldout", help="folder for the held-out runs' seed-averaged profiles")
    ap.add_argument("--csv", default=os.path.join(os.path.dirname(HERE), "state_points.csv"))
    a = ap.parse_args()
    by_system = collections.OrderedDict()
    for r in csv.DictReader(open(a.csv)):
        by_system.setdefault(r["system"], []).append(r)
    os.makedirs(a.out, exist_ok=True)
    for system, rows in by_system.items():
        with open(os.path.join(a.out, f"{system}_points.csv"), "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(POINT_COLUMNS)
            w.writerows(points_rows(rows))
        if not a.heldout:
            continue
        os.makedirs(a.heldout, exist_ok=True)
        unseen = collections.OrderedDict()
        for r in rows:
            if r["role"] == "unseen":
                unseen.setdefault(r["run"].rsplit("_s", 1)[0], {}).setdefault(r["run"], []).append(r)
        for run, seeds in unseen.items():
            avg = seed_average(list(seeds.values()))
            path = os.path.join(a.heldout, f"{system}_{run}.h5")
            balance_runs.write_profile(path, system, run + "_s", avg)
            with h5py.File(path, "r+") as f:  # predict takes phi_bar from the summary
                f["summary"].attrs["phi"] = f.attrs["phi_bar"]
            print(path)


if __name__ == "__main__":
    main()
