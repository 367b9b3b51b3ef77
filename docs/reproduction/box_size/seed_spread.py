"""Seed spread of Kolmogorov profiles against box cross-section and averaging window.

Reads profile CSVs (densus-analyze profiles --csv) named <box>_<window>_s<seed>.csv in the
folder given, and prints, per box and window, the per-run standard deviation between the two
seeds (RMS over bins of |a - b| / sqrt 2) of phi (slab overlap) and the relative one of J and
Theta_s, next to the mean block error the profiles report. Writes seed_spread.csv there.
Usage: /usr/bin/python3 seed_spread.py FOLDER
"""
import csv
import math
import os
import sys


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}


def spread(a, b, key, relative):
    """Per-run sd between two seeds, RMS over bins; and the RMS block error of one run."""
    d, e = [], []
    for x, y, ex, ey in zip(a[key], b[key], a[key + "_err"], b[key + "_err"]):
        scale = 0.5 * (abs(x) + abs(y)) if relative else 1.0
        if scale <= 0:
            continue
        d.append(((x - y) / scale) ** 2 / 2)
        e.append(((ex + ey) / 2 / scale) ** 2)
    return math.sqrt(sum(d) / len(d)), math.sqrt(sum(e) / len(e))


def main(folder):
    names = sorted(f[:-7] for f in os.listdir(folder) if f.endswith("_s1.csv"))
    out = []
    print(f"{'case':24s} {'phi sd':>8s} {'phi err':>8s} {'J sd':>7s} {'J err':>7s} "
          f"{'Th sd':>7s} {'Th err':>7s} {'sd/err phi':>10s}")
    for name in names:
        a = read(os.path.join(folder, name + "_s1.csv"))
        b = read(os.path.join(folder, name + "_s2.csv"))
        phi, phi_e = spread(a, b, "phi_overlap", False)
        j, j_e = spread(a, b, "J", True)
        th, th_e = spread(a, b, "Theta_s", True)
        out.append(dict(case=name, phi_sd=phi, phi_block_err=phi_e, J_rel_sd=j, J_rel_block_err=j_e,
                        Theta_rel_sd=th, Theta_rel_block_err=th_e))
        print(f"{name:24s} {phi:8.4f} {phi_e:8.4f} {j:7.3f} {j_e:7.3f} {th:7.3f} {th_e:7.3f} "
              f"{phi / phi_e:10.2f}")
    with open(os.path.join(folder, "seed_spread.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0]))
        w.writeheader()
        w.writerows(out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
