#!/usr/bin/python3
"""Same results from every integrator: the faster schemes must not change the rheology.

Runs scripts/shear.py (N = 1000, mu_p 0.2, shear rate 0.01, strain 2, seed 1, 1 thread) at
phi 0.50 and 0.56 with the log term off and on, once per integrator, and the Kolmogorov run
(phi 0.55, kappa 0.06, box 10 40 10) per integrator; then prints mu, J, P and the contact
number as block averages over the same strain window (10 blocks; error = sd of the block
means / sqrt(10)) and phi(y) from densus-analyze profiles, side by side with the difference
in units of the combined error. Existing run files are reused (delete them to rerun).

    /usr/bin/python3 bench/integrators/compare_integrators.py --out runs/integrators [--jobs 2]
"""
import argparse
import csv
import itertools
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
PY = "/usr/bin/python3"
ANALYZE = os.path.join(ROOT, "build", "analysis", "densus-analyze")


def shear_args(phi, log_term, integrator, strain):
    a = ["scripts/shear.py", "--phi", str(phi), "--mu-p", "0.2", "--shear-rate", "0.01",
         "--n", "1000", "--strain", str(strain), "--seed", "1", "--threads", "1",
         "--integrator", integrator, "--quiet"]
    # One snapshot per 0.1 strain (the table uses the observables, every 0.01 strain).
    dt = 2e-4 if integrator == "explicit" else None
    if dt:
        a += ["--snapshot-every", str(int(round(0.1 / (0.01 * dt))))]
    return a + ([] if log_term else ["--no-log-term"])


def kolmogorov_args(integrator, strain, seed=2):
    return ["scripts/kolmogorov.py", "--phi", "0.55", "--mu-p", "0.2", "--kappa", "0.06",
            "--box", "10", "40", "10", "--strain", str(strain), "--no-log-term", "--seed", str(seed),
            "--threads", "1", "--integrator", integrator, "--quiet"]


def run(args, out, log):
    if os.path.exists(out) and not os.path.exists(out + ".running"):
        return 0.0
    open(out + ".running", "w").close()
    t0 = time.time()
    with open(log, "w") as f:
        r = subprocess.run([PY] + args + ["--out", out], cwd=ROOT, stdout=f, stderr=subprocess.STDOUT)
    if r.returncode != 0:
        sys.exit(f"failed: {' '.join(args)} (see {log})")
    os.remove(out + ".running")
    return time.time() - t0


def block_stats(t, v, window):
    sel = (t >= window[0]) & (t <= window[1])
    blocks = np.array_split(v[sel], 10)
    means = np.array([b.mean() for b in blocks])
    return v[sel].mean(), means.std(ddof=1) / np.sqrt(len(means))


def homogeneous_table(files, window):
    rows = {}
    for key, path in files.items():
        with h5py.File(path, "r") as f:
            o = f["observables"]
            strain = o["strain/value"][...]
            rows[key] = {q: block_stats(strain, o[f"{q}/value"][...], window)
                         for q in ("mu", "viscous_number", "pressure", "contact_number")}
            rows[key]["dt"] = float(f["parameters"].attrs["dt"])
    return rows


def phi_profile(path, t_start, out_csv):
    subprocess.run([ANALYZE, "profiles", path, "-o", out_csv.replace(".csv", ".h5"), "--csv",
                    out_csv, "--bin-width", "2", "--t-start", str(t_start)], check=True,
                   stdout=subprocess.DEVNULL)
    with open(out_csv) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))]
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="runs/integrators")
    ap.add_argument("--integrators", nargs="+", default=["explicit", "implicit"])
    ap.add_argument("--strain", type=float, default=2.0)
    ap.add_argument("--window", type=float, nargs=2, default=[0.4, 2.0],
                    help="strain window of the averages (default 0.4 2: t = 40..200)")
    ap.add_argument("--kolmogorov-strain", type=float, default=12.0)
    ap.add_argument("--no-kolmogorov", action="store_true")
    ap.add_argument("--seed-spread", type=int, default=None, metavar="SEED",
                    help="also run the last integrator's Kolmogorov run with this seed and print "
                         "the seed-to-seed difference of phi(y) in the same units: the yardstick "
                         "for the integrators' difference (block errors underestimate the spread)")
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    tasks, files, kfiles = [], {}, {}
    for integ, phi, log in itertools.product(a.integrators, (0.50, 0.56), (False, True)):
        key = (phi, log, integ)
        files[key] = os.path.join(out, f"shear_phi{phi}_log{int(log)}_{integ}.h5")
        tasks.append((shear_args(phi, log, integ, a.strain), files[key]))
    if not a.no_kolmogorov:
        for integ in a.integrators:
            kfiles[integ] = os.path.join(out, f"kol_phi0.55_{integ}.h5")
            tasks.append((kolmogorov_args(integ, a.kolmogorov_strain), kfiles[integ]))
        if a.seed_spread is not None:
            integ = a.integrators[-1]
            spread_file = os.path.join(out, f"kol_phi0.55_{integ}_seed{a.seed_spread}.h5")
            tasks.append((kolmogorov_args(integ, a.kolmogorov_strain, a.seed_spread), spread_file))
    # Longest first (explicit runs), so the pool finishes together.
    tasks.sort(key=lambda t: ("explicit" not in t[1], "kol" not in t[1]))
    with ThreadPoolExecutor(a.jobs) as pool:
        walls = list(pool.map(lambda t: run(t[0], t[1], t[1] + ".log"), tasks))
    for (args, path), w in zip(tasks, walls):
        if w:
            print(f"ran {' '.join(args)} --out {path}: {w:.0f} s wall")
    rows = homogeneous_table(files, a.window)
    names = {"mu": "mu", "viscous_number": "J", "pressure": "P", "contact_number": "Z"}
    print(f"\nHomogeneous shear, N 1000, mu_p 0.2, rate 0.01, seed 1; block averages over strain "
          f"{a.window[0]}-{a.window[1]}; |diff| / combined error in brackets")
    ref = a.integrators[0]
    for phi, log in itertools.product((0.50, 0.56), (False, True)):
        for integ in a.integrators:
            r = rows[(phi, log, integ)]
            cells = []
            for q, label in names.items():
                m, e = r[q]
                cell = f"{label} {m:.4g} ± {e:.2g}"
                if integ != ref:
                    m0, e0 = rows[(phi, log, ref)][q]
                    cell += f" [{abs(m - m0) / np.hypot(e, e0):.2f}]"
                cells.append(cell)
            print(f"phi {phi:.2f} log {'on ' if log else 'off'} {integ:9s} dt {r['dt']:.3g}: "
                  + "; ".join(cells))
    if kfiles:
        rate = 2 * np.pi * 0.06 / 40
        t_start = 0.5 * a.kolmogorov_strain / rate
        prof = {i: phi_profile(p, t_start, p.replace(".h5", "_prof.csv")) for i, p in kfiles.items()}
        print(f"\nKolmogorov phi 0.55, kappa 0.06, box 10 40 10, seed 2: phi(y) over strain "
              f"{a.kolmogorov_strain / 2:g}-{a.kolmogorov_strain:g} (bins of 2a)")
        ys = [float(r["y"]) for r in prof[ref]]
        head = "   y " + " ".join(f"{i:>17s}" for i in a.integrators) + "   |diff|/err"
        print(head)
        chi = []
        for k, y in enumerate(ys):
            vals = [(float(prof[i][k]["phi"]), float(prof[i][k].get("phi_err", "nan") or "nan"))
                    for i in a.integrators]
            d = abs(vals[-1][0] - vals[0][0]) / np.hypot(vals[-1][1], vals[0][1])
            chi.append(d)
            print(f"{y:5.1f} " + " ".join(f"{v:8.4f} ± {e:6.4f}" for v, e in vals) + f"   {d:5.2f}")
        print(f"mean |diff|/err {np.nanmean(chi):.2f}, max {np.nanmax(chi):.2f} over {len(chi)} bins")
        if a.seed_spread is not None:
            integ = a.integrators[-1]
            other = phi_profile(spread_file, t_start, spread_file.replace(".h5", "_prof.csv"))
            chi_s = [abs(float(o["phi"]) - float(r["phi"]))
                     / np.hypot(float(o["phi_err"]), float(r["phi_err"]))
                     for o, r in zip(other, prof[integ])]
            print(f"{integ} seed 2 vs seed {a.seed_spread} (same integrator): mean |diff|/err "
                  f"{np.nanmean(chi_s):.2f}, max {np.nanmax(chi_s):.2f} over {len(chi_s)} bins")


if __name__ == "__main__":
    main()
