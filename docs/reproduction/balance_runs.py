#!/usr/bin/env python3
"""The measured momentum balance of every inhomogeneous run of the study, from state_points.csv.

The study's run and profile files are not committed; state_points.csv keeps, per bin of every
inhomogeneous run, phi (by centre), u_x, mu = sigma_xy/P and the box P, which is what
`densus-analyze balance` needs. This script writes each run as a minimal profile file
(sigma_xy = mu P with error mu_err P; the other columns are not needed and hold zeros), with
the run's flow (the kappa of workflow/config/small.yaml; two-harmonic U as a table) and l_d
derived from the composition the config sets (spheres: radii 1 and 1.4 in equal numbers,
1.56; rods AR 1.5: 27/32), runs `densus-analyze balance` on each and prints a markdown table.
    /usr/bin/python3 docs/reproduction/balance_runs.py --analyze build/analysis/densus-analyze \
        --work /tmp/balance_runs > table.md
"""
import argparse
import collections
import csv
import json
import math
import os
import re
import subprocess

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
# workflow/config/small.yaml: boxes and the training kappa per system
BOX = {"spheres_mup0.2": (10, 40, 10), "spheres_mup0.5": (10, 40, 10), "rods_ar1.5": (8, 32, 8)}
KAPPA = {"spheres_mup0.2": 0.06, "spheres_mup0.5": 0.06, "rods_ar1.5": 0.048}
MU_P = {"spheres_mup0.2": 0.2, "spheres_mup0.5": 0.5, "rods_ar1.5": 0.0}
LD = {"spheres_mup0.2": 1.872 / 1.2, "spheres_mup0.5": 1.872 / 1.2, "rods_ar1.5": 27 / 32}
COLUMNS = ["n", "phi", "phi_overlap", "ux", "gammadot", "du", "P_local", "P", "mu", "J",
           "Theta_s"]


def flow_of(system, run):
    """(flow, kappa, (kappa1, kappa2) or None) from the run name and the config."""
    m = re.search(r"TH_phi[0-9.]+_k([0-9.]+)_([0-9.]+)_s", run)
    if m:
        return "tabulated", float(m.group(1)), (float(m.group(1)), float(m.group(2)))
    m = re.search(r"KOL_phi[0-9.]+_k([0-9.]+)_s", run)
    if m:
        return "sinusoidal", float(m.group(1)), None
    return "sinusoidal", KAPPA[system], None


def write_profile(path, system, run, rows):
    lx, ly, lz = BOX[system]
    nb = len(rows)
    flow, kappa, th = flow_of(system, run)
    num = lambda r, k: float(r[k]) if r[k] != "" else 0.0
    P = num(rows[0], "P")
    with h5py.File(path, "w") as f:
        a = f.attrs
        for k, v in {"densus_analysis": "profiles", "source": f"{system}/{run} (state_points.csv)",
                     "flow": flow, "particles": "bodies" if system.startswith("rods") else
                     "spheres", "stress_binning": "centre", "t_start_method": "study",
                     "pressure": "uniform"}.items():
            a[k] = v
        for k, v in {"homogeneous": 0, "n_frames": 1, "nbins": nb}.items():
            a[k] = np.int64(v)
        for k, v in {"t_start": 0.0, "t_end": 0.0, "shear_rate": 0.0, "kappa": kappa,
                     "phi_bar": float(np.mean([num(r, "phi_overlap") for r in rows])),
                     "mu_p": MU_P[system], "Lx": lx, "Ly": ly, "Lz": lz, "delta": 0.4,
                     "eta": 1.0, "a": 1.0, "drag_length": LD[system]}.items():
            a[k] = float(v)
        g = f.create_group("profiles")
        g["y"] = np.array([num(r, "y") for r in rows])
        for c in COLUMNS:
            have = c in rows[0]
            g[c] = np.array([num(r, c) for r in rows]) if have else np.zeros(nb)
            g[c + "_err"] = (np.array([num(r, c + "_err") for r in rows]) if have and
                             c + "_err" in rows[0] else np.zeros(nb))
        s = np.zeros((nb, 3, 3))
        e = np.zeros((nb, 3, 3))
        for b, r in enumerate(rows):
            s[b, 0, 1] = num(r, "mu") * P
            e[b, 0, 1] = num(r, "mu_err") * P
        g["sigma"] = s
        g["sigma_err"] = e
        sm = f.create_group("summary")
        for k in ["phi", "P", "P_err", "mu", "mu_err", "J", "J_err", "Theta_s", "Theta_s_err", "du",
                  "du_err", "gammadot"]:
            sm.attrs[k] = 0.0
        sm.attrs["P"] = P
        sm.attrs["sigma"] = np.zeros(9)
        sm.attrs["sigma_err"] = np.zeros(9)
    table = None
    if th:
        table = path[:-3] + "_flow.csv"
        with open(table, "w") as t:
            t.write("y,U\n")
            for k in range(512):
                y = k * ly / 512
                t.write(f"{y},{th[0] * math.sin(2 * math.pi * y / ly) + th[1] * math.sin(4 * math.pi * y / ly)}\n")
    return flow, table


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--analyze", required=True, help="densus-analyze")
    ap.add_argument("--work", required=True, help="folder for the profile files")
    ap.add_argument("--csv", default=os.path.join(HERE, "state_points.csv"))
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    runs = collections.OrderedDict()
    for r in csv.DictReader(open(a.csv)):
        if r["kind"] == "IH":
            runs.setdefault((r["system"], r["run"]), []).append(r)
    print("| system | run | flow | derived l_d | fitted l_d | chi2/dof | residual/drag (derived) "
          "| residual/drag (fitted) | noise/drag |")
    print("|---|---|---|---|---|---|---|---|---|")
    for (system, run), rows in runs.items():
        path = os.path.join(a.work, f"{system}_{run}.h5")
        flow, table = write_profile(path, system, run, rows)
        cmd = [a.analyze, "balance", path, "-o", path[:-3] + "_balance"]
        if table:
            cmd += ["--table", table]
        subprocess.run(cmd, check=True, capture_output=True)
        j = json.load(open(path[:-3] + "_balance.json"))[path]
        print(f"| {system} | {run} | {flow} | {j['drag_length_derived']:.3f} | "
              f"{j['drag_length_fit']:.3f} ± {j['drag_length_fit_err']:.3f} | {j['chi2_dof']:.2g} | "
              f"{j['residual_over_drag_derived']:.2f} | {j['residual_over_drag_fit']:.2f} | "
              f"{j['noise_over_drag']:.2f} |")


if __name__ == "__main__":
    main()
