#!/usr/bin/env python3
"""A user's tabulated periodic flow U_x(y) (CSV with columns y, U, y increasing within one period
Ly), resampled by periodic linear interpolation at y_k = k Ly / n for the engine
(`scripts/kolmogorov.py --profile`: one U value per line) and for `densus-analyze predict
--table` (CSV y, U; same samples). Prints the largest |dU/dy| of the samples (the shear rate the
run's strain counts)."""
import argparse
import csv
import math
import sys


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "y" not in rows[0] or "U" not in rows[0]:
        raise ValueError(f"{path}: needs columns y and U")
    ys = [float(r["y"]) for r in rows]
    us = [float(r["U"]) for r in rows]
    if len(ys) < 4:
        raise ValueError(f"{path}: needs at least 4 rows")
    if any(b <= a for a, b in zip(ys, ys[1:])):
        raise ValueError(f"{path}: y must increase strictly")
    return ys, us


def periodic_interp(ys, us, ly, x):
    x = math.fmod(x, ly)
    if x < 0:
        x += ly
    n = len(ys)
    k = 0
    while k < n and ys[k] <= x:
        k += 1
    lo, hi = (k + n - 1) % n, k % n
    ylo, yhi = ys[lo] - (ly if k == 0 else 0), ys[hi] + (ly if k == n else 0)
    t = (x - ylo) / (yhi - ylo) if yhi > ylo else 0.0
    return us[lo] + t * (us[hi] - us[lo])


def max_rate(us, ly):
    n = len(us)
    return max(abs(us[(k + 1) % n] - us[k]) for k in range(n)) * n / ly


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--profile", required=True, help="input: CSV y,U over one period")
    ap.add_argument("--Ly", type=float, required=True, help="period (the run's box height)")
    ap.add_argument("--samples", type=int, default=512)
    ap.add_argument("--engine", required=True, help="output: one U per line")
    ap.add_argument("--table", required=True, help="output: CSV y,U")
    a = ap.parse_args(argv)
    if not (a.Ly > 0 and math.isfinite(a.Ly)) or a.samples < 8:
        print("tabulated_flow.py: error: needs --Ly > 0 and --samples >= 8", file=sys.stderr)
        return 2
    try:
        ys, us = read_table(a.profile)
    except (OSError, ValueError) as e:
        print(f"tabulated_flow.py: error: {e}", file=sys.stderr)
        return 2
    if ys[-1] >= a.Ly or ys[0] < 0:
        print(f"tabulated_flow.py: error: {a.profile}: y must lie in [0, Ly = {a.Ly})",
              file=sys.stderr)
        return 2
    sy = [k * a.Ly / a.samples for k in range(a.samples)]
    su = [periodic_interp(ys, us, a.Ly, y) for y in sy]
    with open(a.engine, "w") as f:
        f.write(f"# U_x from {a.profile}, Ly = {a.Ly}, samples at y_k = k Ly / {a.samples}\n")
        f.writelines(f"{u:.17g}\n" for u in su)
    with open(a.table, "w") as f:
        f.write("y,U\n")
        f.writelines(f"{y:.17g},{u:.17g}\n" for y, u in zip(sy, su))
    print(f"max |dU/dy| = {max_rate(su, a.Ly):.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
