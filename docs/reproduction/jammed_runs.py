#!/usr/bin/env python3
"""Flowing or jammed: the evidence for the sinusoidal runs left out of small.yaml.

For each run file (H5MD, scripts/kolmogorov.py), from the last 100 snapshots: the mean u_x in
8 slabs across y, half its peak-to-peak over kappa (of order 0.5 when the suspension flows,
about 0 when it has jammed into a solid that only drifts), and the pressure at the end with
its relative spread over the last fifth of the run (a jammed solid holds P constant).
    /usr/bin/python3 docs/reproduction/jammed_runs.py RUN.h5... > jammed_runs.csv
"""
import argparse
import csv
import sys

import h5py
import numpy as np


def main(paths):
    w = csv.writer(sys.stdout)
    w.writerow(["run", "phi_bar", "mu_p", "kappa", "strain_reached", "ux_amplitude_over_kappa",
                "P_end", "P_rel_spread_last_fifth"] + [f"ux_slab{k}" for k in range(8)])
    for p in paths:
        # a run stopped by hand leaves its live (SWMR) file marked open: read it as SWMR
        with h5py.File(p, "r", swmr=True) as f:
            par = f["parameters"].attrs
            kappa = float(par["kappa"])
            part = f["particles/all"]
            L = float(part["box/edges"][1])
            n = part["velocity/value"].shape[0]
            x = part["position/value"][max(0, n - 100):n]
            v = part["velocity/value"][max(0, n - 100):n]
            y = x[..., 1] % L
            edges = np.linspace(0, L, 9)
            ux = [float(v[..., 0][(y >= edges[k]) & (y < edges[k + 1])].mean()) for k in range(8)]
            P = f["observables/pressure/value"][()]
            strain = float(f["observables/strain/value"][-1])
            tail = P[-max(1, len(P) // 5):]
            w.writerow([p, float(par["phi_target"]), float(par["mu_p"]), kappa, f"{strain:.2f}",
                        f"{(max(ux) - min(ux)) / 2 / kappa:.4f}", f"{P[-1]:.4g}",
                        f"{np.std(tail) / np.mean(tail):.2e}"] + [f"{u:.5f}" for u in ux])


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="sinusoidal run files (scripts/kolmogorov.py)")
    a = ap.parse_args()
    try:
        main(a.runs)
    except (OSError, KeyError) as e:
        sys.exit(f"jammed_runs.py: {e}")
