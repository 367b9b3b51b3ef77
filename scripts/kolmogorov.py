#!/usr/bin/env python3
"""Inhomogeneous (Kolmogorov-type) driving: U_x = kappa sin(2 pi y / Ly) in a fixed periodic box.

Example:
    scripts/kolmogorov.py --phi 0.55 --mu-p 0.2 --kappa 0.06 --box 10 40 10 --strain 5 --out runs/kol.h5
    scripts/kolmogorov.py --rods --aspect-ratio 1.5 --phi 0.55 --kappa 0.06 --box 12 40 12 --out runs/kol_rods.h5

`--strain` counts max shear rate x time (max rate = 2 pi kappa / Ly). `--profile FILE` drives
with a tabulated periodic U_x(y) instead (one value per line at y_k = k Ly / n). Output and
--resume as for scripts/shear.py.

Walls (docs/walls.md): `--walls couette --wall-speed V` (plane Couette between rough walls at
-V and +V), `--walls channel --u-max U` (walls at rest, drag toward the plane Poiseuille
profile) or `--walls tabulated --profile FILE` (U_x at n equally spaced points from the bottom
wall to the top wall, both included: the ends are the walls' velocities), with `--gap H`
(Ly = H + 2 --wall-thickness) or the gap from --box LY; `--strain` then counts the wall
shear rate x time (2 V / H, 4 U / H):
    scripts/kolmogorov.py --walls channel --u-max 0.1 --phi 0.5 --box 12 30 12 --strain 2 --out runs/channel.h5
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # also under python3 -I
import _bootstrap  # noqa: E402

_bootstrap.ensure_densus()  # before numpy: may re-execute with the module's interpreter
from densus import cli, scenes  # noqa: E402
from densus import parameters as table  # noqa: E402


def read_profile(path):
    """U_x samples, one number a line ('#' comments); errors name the file and line."""
    try:
        with open(path) as f:
            lines = f.readlines()
    except OSError as e:
        raise ValueError(f"--profile {path}: cannot read it ({e.strerror or e})") from None
    values = []
    for k, line in enumerate(lines, 1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        try:
            values.append(float(line))
        except ValueError:
            raise ValueError(f"--profile {path}, line {k}: {line.strip()!r} is not a number") from None
    return values


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    cli.add_common_arguments(ap, "runs/kolmogorov.h5")
    table.add_option(ap, "kappa")
    ap.add_argument("--profile", default=None, help="file of U_x samples (tabulated flow)")
    ap.add_argument("--box", type=float, nargs=3, default=(12.0, 40.0, 12.0), metavar=("LX", "LY", "LZ"))
    table.add_option(ap, "total_strain", default=5.0)
    walls = ap.add_argument_group("walls (docs/walls.md)")
    for name in ("walls", "gap", "wall_thickness", "wall_speed", "u_max"):
        table.add_option(walls, name)
    a = ap.parse_args(argv)
    try:
        cli.apply_common_arguments(a)
        cli.check_run_size(a, box=a.box)
        if a.walls != "none" and a.gap is not None:  # the gap sets the box height
            cli.check_run_size(a, box=[a.box[0], a.gap + 2 * a.wall_thickness, a.box[2]],
                               label=f"--gap {a.gap:g}")
        profile = None
        if a.profile:
            profile = read_profile(a.profile)
        if a.walls != "none":
            if (profile is not None) != (a.walls == "tabulated"):
                raise ValueError("--profile goes with --walls tabulated (U_x across the gap) "
                                 "or without --walls (periodic), not with --walls " + a.walls)
            scene, pairs, params = scenes.wall_scene(
                a.walls, phi=a.phi, mu_p=a.mu_p, box=a.box, gap=a.gap,
                wall_thickness=a.wall_thickness, wall_speed=a.wall_speed, u_max=a.u_max,
                profile=profile,
                seed=a.seed, log_term=not a.no_log_term, dt=a.dt, integrator=a.integrator,
                ambient_strain=a.ambient_strain, sort_every=a.sort_every, rods=a.rods,
                aspect_ratio=a.aspect_ratio)
        else:
            scene, pairs, params = scenes.kolmogorov_scene(
                phi=a.phi, mu_p=a.mu_p, kappa=a.kappa, box=a.box, seed=a.seed,
                log_term=not a.no_log_term, dt=a.dt, integrator=a.integrator,
                ambient_strain=a.ambient_strain, sort_every=a.sort_every, profile=profile,
                rods=a.rods, aspect_ratio=a.aspect_ratio)
        scenes.run(scene, pairs, params, a.out, a.strain, cli.default_snapshot_every(a, scene),
                   a.observable_every, a.checkpoint_every, resume=a.resume, quiet=a.quiet,
                   **cli.output_arguments(a))
    except (ValueError, scenes.core.BlowUpError, OSError, KeyboardInterrupt) as e:
        return cli.report_run_errors("kolmogorov.py", a.out, e)
    cli.summarize(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
