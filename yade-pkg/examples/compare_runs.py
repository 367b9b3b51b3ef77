#!/usr/bin/env python3
"""Compares the rheology of H5MD runs (densus layout): YADE + densus engines against native
densus. Means of mu, J, P and the contact number over strain >= --from, with errors from
block averaging (--blocks blocks), optionally up to strain --to, and the difference in units
of the combined error. A side may be several runs (independent seeds), comma-separated: their
means are averaged and the errors combined (sqrt(sum err^2) / k).

    /usr/bin/python3 yade-pkg/examples/compare_runs.py runs/yade.h5 runs/native.h5 --from 0.5
    /usr/bin/python3 yade-pkg/examples/compare_runs.py y1.h5,y2.h5 n1.h5,n2.h5 --from 0.5
"""
import argparse
import sys

import numpy as np


def stats(path, start, blocks, stop=float("inf")):
    import h5py
    with h5py.File(path, "r") as f:
        g = f["observables"]
        strain = g["strain/value"][:]
        keep = (strain >= start) & (strain <= stop)
        if keep.sum() < 2 * blocks:
            raise ValueError(f"{path}: only {keep.sum()} samples at strain >= {start} "
                             f"(last strain {strain[-1]:.3f}); need >= {2 * blocks}")
        out = {"strain": (strain[keep][0], strain[keep][-1])}
        for name in ("mu", "viscous_number", "pressure", "contact_number"):
            v = g[name + "/value"][:][keep].ravel()
            b = np.array([c.mean() for c in np.array_split(v, blocks)])
            out[name] = (v.mean(), b.std(ddof=1) / np.sqrt(blocks))
    return out


def pooled(paths, start, blocks, stop):
    """stats() of each run of a comma-separated list, averaged over the runs."""
    runs = [stats(p, start, blocks, stop) for p in paths.split(",")]
    out = {"strain": (min(r["strain"][0] for r in runs), max(r["strain"][1] for r in runs))}
    for name in ("mu", "viscous_number", "pressure", "contact_number"):
        m = np.mean([r[name][0] for r in runs])
        e = np.sqrt(np.sum([r[name][1] ** 2 for r in runs])) / len(runs)
        out[name] = (m, e)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs=2, help="two H5MD run files (e.g. YADE and native densus), "
                    "each possibly a comma-separated list of runs to pool")
    ap.add_argument("--from", dest="start", type=float, default=0.5,
                    help="first strain of the steady state (default 0.5)")
    ap.add_argument("--to", dest="stop", type=float, default=float("inf"),
                    help="last strain used (default: the end of each run)")
    ap.add_argument("--blocks", type=int, default=5, help="blocks for the error (default 5)")
    a = ap.parse_args()
    if a.blocks < 2:
        ap.error("--blocks must be >= 2")
    try:
        s = [pooled(p, a.start, a.blocks, a.stop) for p in a.runs]
    except (OSError, ValueError, KeyError) as e:
        print(f"compare_runs.py: error: {e}", file=sys.stderr)
        sys.exit(2)
    print(f"{'':<16}{a.runs[0]:>28}{a.runs[1]:>28}{'diff/err':>10}")
    for name in ("mu", "viscous_number", "pressure", "contact_number"):
        (m0, e0), (m1, e1) = s[0][name], s[1][name]
        z = (m0 - m1) / np.hypot(e0, e1) if (e0 or e1) else float("inf")
        print(f"{name:<16}{m0:>18.4g} ± {e0:<7.2g}{m1:>18.4g} ± {e1:<7.2g}{z:>10.2f}")
    for p, st in zip(a.runs, s):
        print(f"{p}: strain {st['strain'][0]:.3f} .. {st['strain'][1]:.3f}")


if __name__ == "__main__":
    main()
