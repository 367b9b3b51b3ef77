#!/usr/bin/env python3
"""Homogeneous simple shear of bidisperse frictional spheres or rigid rods (SPEC §1-5).

Example:
    scripts/shear.py --phi 0.55 --mu-p 0.2 --shear-rate 0.01 --n 500 --strain 0.05 --out runs/demo.h5
    scripts/shear.py --rods --aspect-ratio 2 --phi 0.55 --n 300 --strain 1 --out runs/rods.h5
    scripts/shear.py --pressure 1 --viscous-number 1e-3 --phi 0.58 --n 1000 --strain 10 --out runs/j1e-3.h5

Writes <out> (H5MD, docs/FILE_FORMAT.md) and <out>.checkpoint.h5; rerun the same command
with --resume to continue an interrupted run from its last checkpoint.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # also under python3 -I
import _bootstrap  # noqa: E402

_bootstrap.ensure_densus()  # before numpy: may re-execute with the module's interpreter
from densus import cli, scenes  # noqa: E402
from densus import parameters as table  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    cli.add_common_arguments(ap, "runs/shear.h5")
    table.add_option(ap, "shear_rate")
    pc = ap.add_argument_group(
        "pressure-imposed shear", "impose the particle normal stress instead of the volume: "
        "the box height follows it and --phi only sets the start (docs/pressure_control.md)")
    for name in ("pressure_target", "viscous_number_target", "pressure_measure",
                 "barostat_strain"):
        table.add_option(pc, name)
    size = ap.add_mutually_exclusive_group()
    size.add_argument("--n", type=int, default=None,
                      help="number of particles, or of rods with --rods (default 1000)")
    size.add_argument("--box", type=float, nargs=3, metavar=("LX", "LY", "LZ"),
                      help="box edges; the particle number follows from phi")
    ap.add_argument("--aspect", type=float, nargs=3, default=(1.0, 1.0, 1.0),
                    help="box aspect with --n (paper: 1 5 1)")
    table.add_option(ap, "total_strain", default=2.0)
    a = ap.parse_args(argv)
    if a.n is None and a.box is None:
        a.n = 1000
    if a.shear_rate is None and not (a.pressure is not None and a.viscous_number is not None):
        a.shear_rate = 0.01
    try:
        cli.apply_common_arguments(a)
        cli.check_run_size(a, box=a.box)
        # On --resume the same arguments rebuild the same scene (the packing is reproducible
        # by seed and cheap); scenes.run then restores the checkpoint's state into it.
        scene, pairs, params = scenes.shear_scene(
            phi=a.phi, mu_p=a.mu_p, shear_rate=a.shear_rate, n=a.n, box=a.box, aspect=a.aspect,
            seed=a.seed, log_term=not a.no_log_term, dt=a.dt, integrator=a.integrator,
            ambient_strain=a.ambient_strain, sort_every=a.sort_every, rods=a.rods,
            aspect_ratio=a.aspect_ratio, pressure=a.pressure, viscous_number=a.viscous_number,
            pressure_measure=a.pressure_measure, barostat_strain=a.barostat_strain)
        scenes.run(scene, pairs, params, a.out, a.strain, cli.default_snapshot_every(a, scene),
                   a.observable_every, a.checkpoint_every, resume=a.resume, quiet=a.quiet,
                   **cli.output_arguments(a))
    except (ValueError, scenes.core.BlowUpError, OSError, KeyboardInterrupt) as e:
        return cli.report_run_errors("shear.py", a.out, e)
    cli.summarize(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
