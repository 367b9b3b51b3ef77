#!/usr/bin/env python3
"""Two-harmonic periodic flow U_x = kappa1 sin(2 pi y/Ly) + kappa2 sin(4 pi y/Ly), written
for the engine (`scripts/kolmogorov.py --profile`: one U value per line at y_k = k Ly / n)
and for `densus-analyze predict --table` (CSV with columns y, U; same samples)."""
import argparse
import math
import sys


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--kappa1", type=float, required=True)
    ap.add_argument("--kappa2", type=float, required=True)
    ap.add_argument("--Ly", type=float, required=True)
    ap.add_argument("--samples", type=int, default=512)
    ap.add_argument("--engine", required=True, help="output: one U per line")
    ap.add_argument("--table", required=True, help="output: CSV y,U")
    a = ap.parse_args(argv)
    if not (a.Ly > 0 and math.isfinite(a.Ly)):
        print(f"two_harmonic.py: error: --Ly = {a.Ly} is invalid: must be > 0", file=sys.stderr)
        return 2
    if a.samples < 8:
        print(f"two_harmonic.py: error: --samples = {a.samples} is invalid: must be >= 8",
              file=sys.stderr)
        return 2
    ys = [k * a.Ly / a.samples for k in range(a.samples)]
    us = [a.kappa1 * math.sin(2 * math.pi * y / a.Ly) + a.kappa2 * math.sin(4 * math.pi * y / a.Ly)
          for y in ys]
    with open(a.engine, "w") as f:
        f.write(f"# U_x = {a.kappa1} sin(2 pi y/Ly) + {a.kappa2} sin(4 pi y/Ly), Ly = {a.Ly}, "
                f"samples at y_k = k Ly / {a.samples}\n")
        f.writelines(f"{u:.17g}\n" for u in us)
    with open(a.table, "w") as f:
        f.write("y,U\n")
        f.writelines(f"{y:.17g},{u:.17g}\n" for y, u in zip(ys, us))
    return 0


if __name__ == "__main__":
    sys.exit(main())
