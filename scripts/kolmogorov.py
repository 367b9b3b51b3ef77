#!/usr/bin/env python3
"""Inhomogeneous (Kolmogorov-type) driving: U_x = kappa sin(2 pi y / Ly) in a fixed periodic box.

Example:
    scripts/kolmogorov.py --phi 0.55 --mu-p 0.2 --kappa 0.03 --box 12 40 12 --strain 5 --out runs/kol.h5

`--strain` counts max shear rate x time (max rate = 2 pi kappa / Ly). `--profile FILE` drives
with a tabulated periodic U_x(y) instead (one value per line at y_k = k Ly / n). Output and
--resume as for scripts/shear.py.
"""
import argparse
import os
import sys

sys.path.insert(0, os.environ.get("DENSUS_PYTHONPATH",
                                  os.path.join(os.path.dirname(__file__), "..", "build", "python")))
import densus  # noqa: E402
from densus import scenes  # noqa: E402
from shear import summarize  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--phi", type=float, default=0.55, help="mean volume fraction (0, %.3f]" % densus.MAX_PACKING_PHI)
    ap.add_argument("--mu-p", type=float, default=None,
                    help="interparticle friction >= 0 (default 0.2 for spheres, 0 for rods)")
    ap.add_argument("--rods", action="store_true", help="rigid rods instead of bidisperse spheres")
    ap.add_argument("--aspect-ratio", type=float, default=2.0, help="rod aspect ratio (1.5, 2, 3, ...)")
    ap.add_argument("--kappa", type=float, default=0.03, help="amplitude of U_x > 0")
    ap.add_argument("--profile", default=None, help="file of U_x samples (tabulated flow)")
    ap.add_argument("--box", type=float, nargs=3, default=(12.0, 40.0, 12.0), metavar=("LX", "LY", "LZ"))
    ap.add_argument("--strain", type=float, default=5.0, help="max shear rate x time > 0")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-log-term", action="store_true")
    ap.add_argument("--dt", type=float, default=None)
    ap.add_argument("--snapshot-every", type=int, default=None)
    ap.add_argument("--observable-every", type=int, default=None)
    ap.add_argument("--checkpoint-every", type=int, default=None)
    ap.add_argument("--threads", type=int, default=None)
    ap.add_argument("--out", default="runs/kolmogorov.h5")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    if a.threads:
        densus.set_num_threads(a.threads)
    if a.mu_p is None:
        a.mu_p = 0.0 if a.rods else 0.2
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    try:
        profile = None
        if a.profile:
            with open(a.profile) as f:
                profile = [float(line) for line in f if line.strip() and not line.startswith("#")]
        scene, pairs, params = scenes.kolmogorov_scene(
            phi=a.phi, mu_p=a.mu_p, kappa=a.kappa, box=a.box, seed=a.seed,
            log_term=not a.no_log_term, dt=a.dt, profile=profile, rods=a.rods,
            aspect_ratio=a.aspect_ratio)
        steps_per_strain = 1.0 / (scene.flow.max_shear_rate * scene.dt)
        snap = a.snapshot_every or max(1, int(round(0.01 * steps_per_strain)))
        scenes.run(scene, pairs, params, a.out, a.strain, snap, a.observable_every,
                   a.checkpoint_every, resume=a.resume, quiet=a.quiet)
    except ValueError as e:
        print(f"kolmogorov.py: error: {e}", file=sys.stderr)
        return 2
    summarize(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
