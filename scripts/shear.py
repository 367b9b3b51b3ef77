#!/usr/bin/env python3
"""Homogeneous simple shear of bidisperse frictional spheres (SPEC §1-5).

Example (the README's demo):
    scripts/shear.py --phi 0.55 --mu-p 0.2 --shear-rate 0.01 --n 500 --strain 0.05 --out runs/demo.h5

Writes <out> (H5MD, docs/FILE_FORMAT.md) and <out>.checkpoint.h5; rerun the same command
with --resume to continue an interrupted run from its last checkpoint.
"""
import argparse
import os
import sys

sys.path.insert(0, os.environ.get("DENSUS_PYTHONPATH",
                                  os.path.join(os.path.dirname(__file__), "..", "build", "python")))
import densus  # noqa: E402
from densus import scenes  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--phi", type=float, default=0.55, help="volume fraction (0, %.3f]" % densus.MAX_PACKING_PHI)
    ap.add_argument("--mu-p", type=float, default=None,
                    help="interparticle friction >= 0 (default 0.2 for spheres, 0 for rods)")
    ap.add_argument("--rods", action="store_true",
                    help="rigid rods of --aspect-ratio instead of bidisperse spheres (SPEC 3.4)")
    ap.add_argument("--aspect-ratio", type=float, default=2.0,
                    help="rod aspect ratio with --rods: 1.5, 2, 3, ... (n_s = 2 AR - 1 spheres at spacing a)")
    ap.add_argument("--shear-rate", type=float, default=0.01, help="gammadot > 0 (St = gammadot a^2)")
    size = ap.add_mutually_exclusive_group()
    size.add_argument("--n", type=int, default=None, help="number of particles, or of rods with --rods (default 1000)")
    size.add_argument("--box", type=float, nargs=3, metavar=("LX", "LY", "LZ"),
                      help="box edges; the particle number follows from phi")
    ap.add_argument("--aspect", type=float, nargs=3, default=(1.0, 1.0, 1.0),
                    help="box aspect with --n (paper: 1 5 1)")
    ap.add_argument("--strain", type=float, default=2.0, help="total strain > 0")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-log-term", action="store_true", help="switch the log shear lubrication off")
    ap.add_argument("--dt", type=float, default=None, help="override the automatic time step")
    ap.add_argument("--snapshot-every", type=int, default=None, help="steps between particle snapshots")
    ap.add_argument("--observable-every", type=int, default=None, help="steps between observables")
    ap.add_argument("--checkpoint-every", type=int, default=None, help="steps between checkpoints")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads")
    ap.add_argument("--out", default="runs/shear.h5")
    ap.add_argument("--resume", action="store_true", help="continue from <out>.checkpoint.h5")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    if a.threads:
        densus.set_num_threads(a.threads)
    if a.mu_p is None:
        a.mu_p = 0.0 if a.rods else 0.2
    if a.n is None and a.box is None:
        a.n = 1000
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    try:
        # On --resume the same arguments rebuild the same scene (the packing is reproducible
        # by seed and cheap); scenes.run then restores the checkpoint's state into it.
        scene, pairs, params = scenes.shear_scene(
            phi=a.phi, mu_p=a.mu_p, shear_rate=a.shear_rate, n=a.n, box=a.box, aspect=a.aspect,
            seed=a.seed, log_term=not a.no_log_term, dt=a.dt, rods=a.rods,
            aspect_ratio=a.aspect_ratio)
        steps_per_strain = 1.0 / (a.shear_rate * scene.dt)
        snap = a.snapshot_every or max(1, int(round(0.01 * steps_per_strain)))
        scenes.run(scene, pairs, params, a.out, a.strain, snap, a.observable_every,
                   a.checkpoint_every, resume=a.resume, quiet=a.quiet)
    except ValueError as e:
        print(f"shear.py: error: {e}", file=sys.stderr)
        return 2
    summarize(a.out)
    return 0


def summarize(path):
    """Prints the time-averaged rheology of the second half of the run."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        obs = f["observables"]
        n = len(obs["mu/value"])
        half = slice(n // 2, n)
        print(f"{path}: {n} observable samples, strain {obs['strain/value'][-1]:.4f}")
        for name in ["pressure", "shear_stress", "mu", "viscous_number", "contact_number", "max_stokes_number"]:
            v = obs[name + "/value"][half]
            print(f"  {name:18s} mean {np.mean(v): .5g}  (second half of the run, {len(v)} samples)")


if __name__ == "__main__":
    sys.exit(main())
