#!/usr/bin/python3
"""File size and write/read cost per snapshot of the H5MD writer, with and without --compress.

    /usr/bin/python3 tools/io_cost.py [--n 1000 100000] [--snapshots 20]

The particle state is that of a real sheared suspension: a short N = 1000 run (phi 0.55,
mu_p 0.2), tiled into copies of its box for larger N (so positions, velocities and the many
zero stresses of particles without contacts compress as they do in a run). For each N and
each setting the writer appends `--snapshots` snapshots (of real forces and stresses, so
the time is the writer's: gathering, full-step velocities, HDF5, flush: steps with the
writer minus steps without); then one snapshot of
every per-particle series is read back with h5py. Prints bytes per snapshot, ms per
snapshot written and read.
"""
import argparse
import os
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import _bootstrap  # noqa: E402

_bootstrap.ensure_densus()
import h5py  # noqa: E402
import numpy as np  # noqa: E402

import densus  # noqa: E402
from densus import scenes  # noqa: E402

SERIES = ["position", "image", "velocity", "angular_velocity", "stress", "stress_contact"]


def sheared_state():
    scene, pairs, _ = scenes.shear_scene(phi=0.55, mu_p=0.2, shear_rate=0.01, n=1000, seed=1,
                                         log_term=False)
    scene.run(2000)
    return scene


def tiled_scene(src, n):
    """A scene of `n` particles made of copies of src's box (positions and velocities)."""
    p = src.particles
    k = int(np.ceil((n / len(p)) ** (1 / 3) - 1e-9))
    L = np.asarray(src.box.edges)
    box = densus.Box(*(L * k))
    scene = densus.Scene(box, densus.SimpleShear(0.01, box.edges[1]))
    q = scene.particles
    # Each copy is jiggled (1e-3 a, 1e-3 relative in velocity), or deflate would find the
    # copies repeated within its 32 kB window and compress unrealistically well.
    rng = np.random.default_rng(1)
    for cell in np.ndindex(k, k, k):
        for i in range(len(p)):
            if len(q) < n:
                x = p.x[i] + L * np.asarray(cell) + 1e-3 * rng.standard_normal(3)
                q.add(x, p.radius[i], 1.0, int(p.species[i]))
    reps = -(-n // len(p))
    q.v[:] = np.tile(p.v, (reps, 1))[:n] * (1 + 1e-3 * rng.standard_normal((n, 3)))
    q.w[:] = np.tile(p.w, (reps, 1))[:n] * (1 + 1e-3 * rng.standard_normal((n, 3)))
    scene.dt = src.dt
    return scene


def force_engines():
    return [densus.PairForces(densus.Lubrication(log_term=False), densus.HookeanContact(mu_p=0.2)),
            densus.StokesDrag()]


def measure(scene, compress, snapshots, folder):
    """Writer cost = time of steps with the writer (a snapshot each) - time without; the
    particles do not move (no integrator), so every step costs the same."""
    out = os.path.join(folder, f"io_{len(scene.particles)}_{int(compress)}.h5")
    forces = force_engines()
    scene.forces = forces
    scene.run(1)
    t0 = time.perf_counter()
    scene.run(snapshots)
    t_base = time.perf_counter() - t0
    w = densus.H5MDWriter(scene, out, 1, 1, {}, compress=compress, live=True)
    scene.add_operation(w, w.trigger)
    scene.run(1)  # first snapshot: creates the first chunks
    size0 = os.path.getsize(out)
    t0 = time.perf_counter()
    scene.run(snapshots)
    t_write = (time.perf_counter() - t0 - t_base) / snapshots
    w.close()
    size = (os.path.getsize(out) - size0) / snapshots
    with h5py.File(out, "r") as f:
        t0 = time.perf_counter()
        reads = 0
        for k in range(1, snapshots + 1, max(1, snapshots // 5)):
            for s in SERIES:
                f[f"particles/all/{s}/value"][k]
            reads += 1
        t_read = (time.perf_counter() - t0) / reads
    os.remove(out)
    return size, size0, t_write, t_read


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[1000, 100000])
    ap.add_argument("--snapshots", type=int, default=20)
    a = ap.parse_args()
    src = sheared_state()
    print(f"{'N':>8} {'compress':>8} {'bytes/snapshot':>15} {'first snapshot file':>20} "
          f"{'write ms':>9} {'read ms':>8}")
    with tempfile.TemporaryDirectory() as folder:
        for n in a.n:
            scene = src if n == len(src.particles) else tiled_scene(src, n)
            for compress in (False, True):
                size, size0, tw, tr = measure(scene, compress, a.snapshots, folder)
                print(f"{n:>8} {str(compress):>8} {size:>15,.0f} {size0:>20,} "
                      f"{1e3 * tw:>9.2f} {1e3 * tr:>8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
