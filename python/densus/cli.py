"""Command-line pieces shared by the scene scripts in scripts/: common options, their
post-processing, and the closing rheology summary."""
import os
import sys

from . import _densus as core


def add_common_arguments(ap, out_default):
    """Options every scene script has (material, particles, output, run control)."""
    ap.add_argument("--phi", type=float, default=0.55,
                    help="(mean) volume fraction (0, %.3f]" % core.MAX_PACKING_PHI)
    ap.add_argument("--mu-p", type=float, default=None,
                    help="interparticle friction >= 0 (default 0.2 for spheres, 0 for rods)")
    ap.add_argument("--rods", action="store_true",
                    help="rigid rods of --aspect-ratio instead of bidisperse spheres (SPEC 3.4)")
    ap.add_argument("--aspect-ratio", type=float, default=2.0,
                    help="rod aspect ratio with --rods: 1.5, 2, 3, ... (n_s = 2 AR - 1 spheres at spacing a)")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--no-log-term", action="store_true", help="switch the log shear lubrication off")
    ap.add_argument("--ambient-strain", action="store_true",
                    help="squeeze on v_n - h n.E.n (LAMMPS lubricate/poly's form); default: v_n")
    ap.add_argument("--integrator", default="implicit", choices=("implicit", "shardlow", "explicit"),
                    help="squeeze lubrication: implicit (default; backward Euler pair by pair), "
                         "shardlow (exact pairwise splitting) or explicit (dt ~6x smaller)")
    ap.add_argument("--dt", type=float, default=None, help="override the automatic time step")
    ap.add_argument("--snapshot-every", type=int, default=None, help="steps between particle snapshots")
    ap.add_argument("--observable-every", type=int, default=None, help="steps between observables")
    ap.add_argument("--checkpoint-every", type=int, default=None, help="steps between checkpoints")
    ap.add_argument("--threads", type=int, default=None, help="OpenMP threads")
    ap.add_argument("--out", default=out_default)
    ap.add_argument("--resume", action="store_true", help="continue from <out>.checkpoint.h5")
    ap.add_argument("--quiet", action="store_true")


def apply_common_arguments(a):
    """Threads, the friction default for rods, the output folder."""
    if a.threads:
        core.set_num_threads(a.threads)
    if a.mu_p is None:
        a.mu_p = 0.0 if a.rods else 0.2
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)


def default_snapshot_every(a, scene):
    """One snapshot per 0.01 strain (max shear rate x time) unless given."""
    steps_per_strain = 1.0 / (scene.flow.max_shear_rate * scene.dt)
    return a.snapshot_every or max(1, int(round(0.01 * steps_per_strain)))


def summarize(path, stream=sys.stdout):
    """Prints the time-averaged rheology of the second half of the run."""
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        obs = f["observables"]
        n = len(obs["mu/value"])
        half = slice(n // 2, n)
        print(f"{path}: {n} observable samples, strain {obs['strain/value'][-1]:.4f}", file=stream)
        for name in ["pressure", "shear_stress", "mu", "viscous_number", "contact_number",
                     "max_stokes_number"]:
            v = obs[name + "/value"][half]
            print(f"  {name:18s} mean {np.mean(v): .5g}  (second half of the run, {len(v)} samples)",
                  file=stream)
