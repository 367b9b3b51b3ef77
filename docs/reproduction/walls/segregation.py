"""Size segregation across the gap of wall-bounded runs of the bidisperse spheres (radii a and
1.4 a, equal numbers): the number fraction of small spheres, and the volume fraction of each
size, in bins across the gap, from the snapshots of the steady window (strain >= --from).
Di Vaira et al. (J. Fluid Mech. 2022, doi:10.1017/jfm.2022.166) find, in bidisperse channel
flows with a plug, the small particles forming the plug and the large ones pushed to the walls.

usage: /usr/bin/python3 segregation.py RUN.h5 [...] [--from STRAIN] [--bin 2] [--csv FILE]
  prints, per run, the small-sphere number fraction in the centre fifth, the fifths next to the
  walls (beyond 2.8 a) and the first 2.8 a, with the snapshot-to-snapshot spread of the means
"""
import argparse
import os

import h5py
import numpy as np

NEAR_WALL = 2.8


def fractions(path, strain_from, width):
    with h5py.File(path, "r") as f:
        p = f["parameters"].attrs
        y0, y1, rate = float(p["y_bottom"]), float(p["y_top"]), float(p["max_shear_rate"])
        rad = f["particles/all/radius"][...]
        free = f["particles/all/wall"][...] == 0
        small = free & (rad < 1.2)
        pos = f["particles/all/position"]
        t = pos["time"][...]
        frames = np.nonzero(t * rate >= strain_from)[0]
        H = y1 - y0
        yc = 0.5 * (y0 + y1)
        regions = {"centre fifth": [(yc - 0.1 * H, yc + 0.1 * H)],
                   "fifths by the walls": [(y0 + NEAR_WALL, y0 + NEAR_WALL + 0.2 * H),
                                           (y1 - NEAR_WALL - 0.2 * H, y1 - NEAR_WALL)],
                   "first 2.8 a": [(y0 - 1.5, y0 + NEAR_WALL), (y1 - NEAR_WALL, y1 + 1.5)]}
        edges = np.arange(y0, y1 + 1e-9, width)
        per_frame = {k: [] for k in regions}
        counts_small = np.zeros(len(edges) - 1)
        counts_all = np.zeros(len(edges) - 1)
        for k in frames:
            y = pos["value"][k][:, 1]
            for name, spans in regions.items():
                inside = np.zeros(len(y), bool)
                for lo, hi in spans:
                    inside |= (y >= lo) & (y < hi)
                n_all = (inside & free).sum()
                per_frame[name].append((inside & small).sum() / n_all if n_all else np.nan)
            counts_small += np.histogram(y[small], edges)[0]
            counts_all += np.histogram(y[free], edges)[0]
    name = os.path.splitext(os.path.basename(path))[0]
    stats = {k: (np.nanmean(v), np.nanstd(v) / np.sqrt(max(1, len(v)))) for k, v in
             per_frame.items()}
    centres = 0.5 * (edges[1:] + edges[:-1])
    with np.errstate(invalid="ignore", divide="ignore"):
        profile = counts_small / counts_all
    return name, len(frames), stats, centres, profile, small[free].mean()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="strain_from", type=float, default=20.0,
                    help="first strain of the steady window (default 20)")
    ap.add_argument("--bin", type=float, default=2.0, help="bin width of the profile (a)")
    ap.add_argument("--csv", help="the profiles: run, y, small-sphere number fraction")
    a = ap.parse_args()
    print("| run | snapshots | all | centre fifth | fifths by the walls | first 2.8 a by a wall |")
    print("|---|---|---|---|---|---|")
    rows = []
    for path in a.runs:
        name, n, st, yc, prof, overall = fractions(path, a.strain_from, a.bin)
        cells = " | ".join(f"{st[k][0]:.3f} +- {st[k][1]:.3f}" for k in
                           ("centre fifth", "fifths by the walls", "first 2.8 a"))
        print(f"| {name} | {n} | {overall:.3f} | {cells} |")
        rows += [(name, y, v) for y, v in zip(yc, prof)]
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("run,y,small_number_fraction\n")
            for name, y, v in rows:
                f.write(f"{name},{y:.3f},{v:.5f}\n")


if __name__ == "__main__":
    main()
