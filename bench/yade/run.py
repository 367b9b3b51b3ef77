#!/usr/bin/env python3
"""Cost per step and per unit strain of the ways to run the paper's suspension at N = 1000
(phi 0.55, mu_p 0.2, shear rate 0.01, log term off, one thread), side by side:

  YADE alone (its contact law only; and with YADE's own Law2_ScGeom_ImplicitLubricationPhys
  and LinearDragEngine at the implicit step, the YADE-native anchor), YADE + densus engines
  (explicit squeeze at dt 2e-4 with the C-API and the Python-loop gather; implicit squeeze at
  native densus' step), native densus explicit and implicit (scene.run).

    /usr/bin/python3 bench/yade/run.py [--n 1000] [--steps 2000]

Prints the time step, microseconds per particle-step, CPU seconds per unit strain and, for
the densus engine, the gather / compute / scatter parts. Timings only: not a test."""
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


def native(n, steps, implicit):
    sys.path.insert(0, os.path.join(BUILD, "python"))
    import densus
    densus.set_num_threads(1)
    pack = densus.random_packing(phi=0.55, n=n, seed=1)
    scene = densus.Scene(pack.box, densus.SimpleShear(0.01, pack.box.edges[1]))
    for x, a, s in zip(pack.x, pack.radius, pack.species):
        scene.particles.add(x, a, 1.0, s)
    pairs = densus.PairForces(densus.Lubrication(log_term=False), densus.HookeanContact(mu_p=0.2))
    scene.forces = [pairs, densus.StokesDrag()]
    scene.integrator = densus.SplitIntegrator(densus.LubricationSplitting(pairs)
                                              if implicit else None)
    if implicit:
        scene.choose_time_step()
    else:
        scene.dt = 2e-4
    scene.run(200)
    t0 = time.process_time()
    scene.run(steps)
    el = time.process_time() - t0
    return dict(mode="native_implicit" if implicit else "native", n=n, steps=steps,
                us_per_particle_step=el / steps / n * 1e6, dt=scene.dt)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--steps", type=int, default=2000)
    a = ap.parse_args()
    if a.n < 10 or a.steps < 10:
        ap.error("--n and --steps must be >= 10")
    rows = [yade("yade", a.n, a.steps), yade("yade_lub", a.n, a.steps),
            yade("densus", a.n, a.steps), yade("densus_python", a.n, max(10, a.steps // 2)),
            yade("densus_implicit", a.n, a.steps), native(a.n, a.steps, False),
            native(a.n, a.steps, True)]
    print(f"{'path':<44}{'dt':>9}{'us/particle-step':>18}{'s/strain':>10}{'gather':>9}"
          f"{'compute':>9}{'scatter':>9}")
    names = {"yade": "YADE alone (contact law only)",
             "yade_lub": "YADE alone (ImplicitLubricationPhys, drag)",
             "densus": "YADE + densus explicit (C-API gather)",
             "densus_python": "YADE + densus explicit (Python loop)",
             "densus_implicit": "YADE + densus implicit",
             "native": "densus native explicit",
             "native_implicit": "densus native implicit"}
    for r in rows:
        parts = "".join(f"{r.get(k + '_us_per_particle_step', float('nan')):>9.2f}"
                        for k in ("gather", "compute", "scatter"))
        # Seconds of CPU per unit strain at shear rate 0.01: (us per particle-step) N / (rate dt).
        r["s_per_strain"] = r["us_per_particle_step"] * 1e-6 * r["n"] / (0.01 * r["dt"])
        print(f"{names[r['mode']]:<44}{r['dt']:>9.2e}{r['us_per_particle_step']:>18.2f}"
              f"{r['s_per_strain']:>10.1f}{parts}")
    print(json.dumps(rows))


if __name__ == "__main__":
    main()
