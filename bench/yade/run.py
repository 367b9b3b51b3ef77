#!/usr/bin/env python3
"""Cost per step of the three ways to run the paper's suspension at N = 1000 (phi 0.55,
mu_p 0.2, shear rate 0.01, log term off, one thread), side by side:

  YADE alone (its contact law only), YADE + densus engines (C-API gather, and Python-loop
  gather), native densus (scene.run).

    /usr/bin/python3 bench/yade/run.py [--n 1000] [--steps 2000]

Prints microseconds per particle-step and, for the densus engine, the gather / compute /
scatter parts. Timings only: not a test."""
import argparse
import json
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
BUILD = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))


def yade(mode, n, steps):
    env = dict(os.environ, OMP_NUM_THREADS="1", DENSUS_BUILD=BUILD)
    r = subprocess.run(["yade", "-n", "-j1", "-x", os.path.join(HERE, "bench_yade_step.py"),
                        f"mode={mode}", f"n={n}", f"steps={steps}"], capture_output=True,
                       text=True, env=env)
    for line in r.stdout.splitlines():
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    raise RuntimeError(f"yade {mode} failed:\n{r.stdout[-2000:]}\n{r.stderr[-2000:]}")


def native(n, steps):
    sys.path.insert(0, os.path.join(BUILD, "python"))
    import densus
    densus.set_num_threads(1)
    pack = densus.random_packing(phi=0.55, n=n, seed=1)
    scene = densus.Scene(pack.box, densus.SimpleShear(0.01, pack.box.edges[1]))
    for x, a, s in zip(pack.x, pack.radius, pack.species):
        scene.particles.add(x, a, 1.0, s)
    pairs = densus.PairForces(densus.Lubrication(log_term=False), densus.HookeanContact(mu_p=0.2))
    scene.forces = [pairs, densus.StokesDrag()]
    scene.integrator = densus.SplitIntegrator()
    scene.dt = 2e-4
    scene.run(200)
    t0 = time.process_time()
    scene.run(steps)
    el = time.process_time() - t0
    return dict(mode="densus native", n=n, steps=steps, us_per_particle_step=el / steps / n * 1e6)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=2000)
    a = ap.parse_args()
    if a.n < 10 or a.steps < 10:
        ap.error("--n and --steps must be >= 10")
    rows = [yade("yade", a.n, a.steps), yade("densus", a.n, a.steps),
            yade("densus_python", a.n, max(10, a.steps // 2)), native(a.n, a.steps)]
    print(f"{'path':<34}{'us/particle-step':>18}{'gather':>9}{'compute':>9}{'scatter':>9}")
    names = {"yade": "YADE alone (contact law only)",
             "densus": "YADE + densus (C-API gather)",
             "densus_python": "YADE + densus (Python loop)",
             "densus native": "densus native"}
    for r in rows:
        parts = "".join(f"{r.get(k + '_us_per_particle_step', float('nan')):>9.2f}"
                        for k in ("gather", "compute", "scatter"))
        print(f"{names[r['mode']]:<34}{r['us_per_particle_step']:>18.2f}{parts}")
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
