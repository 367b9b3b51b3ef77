# The paper's dense suspension (Bhowmik & Ness 2025) as a YADE script: YADE's Hookean contact
# and Coulomb friction (Law2_ScGeom_FrictPhys_CundallStrack, k_n = k_t = 7000 for every
# pair), densus' Stokes drag and regularised lubrication as a YADE engine, output in the
# densus H5MD layout (densus-analyze reads it unchanged).
#
#   yade -n -j1 -x yade-pkg/examples/suspension.py phi=0.55 n=500 mu_p=0.2 \
#        shear_rate=0.01 strain=1.5 out=runs/yade_phi055.h5
#   yade -n -j1 -x yade-pkg/examples/suspension.py flow=sinusoidal kappa=0.06 box=10,40,10 \
#        phi=0.55 strain=2 out=runs/yade_kol.h5
#   ... rods=1 aspect_ratio=2 mu_p=0 n=300   (rods as YADE clumps, SPEC §3.4)
#   ... squeeze=explicit                      (explicit squeeze, dt 2e-4)
#
# Options (key=value): flow (shear|sinusoidal), phi (0, 0.635], n, box=Lx,Ly,Lz,
# aspect=ax,ay,az, mu_p >= 0, shear_rate > 0, kappa > 0, strain > 0, seed, log_term (0|1),
# dt > 0 (default: native densus' step for squeeze=implicit, 2e-4 for explicit), out,
# snapshot_every, observable_every, rods (0|1), aspect_ratio, gather (c|python),
# squeeze (implicit|explicit: the lubrication's squeeze term, SPEC §4).
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))  # yade execfile: not __file__
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(HERE, "..", "..",
                                                                               "build")), "python"))

DEFAULTS = dict(flow="shear", phi=0.55, n=500, box=None, aspect="1,1,1", mu_p=0.2,
                shear_rate=0.01, kappa=0.06, strain=1.5, seed=1, log_term=0, dt=None,
                out="yade_suspension.h5", snapshot_every=0, observable_every=0, rods=0,
                aspect_ratio=2.0, gather="c", squeeze="implicit")


def fail(msg):
    print(f"suspension.py: error: {msg}", file=sys.stderr)
    sys.stderr.flush()
    os._exit(2)


def parse(argv):
    opt = dict(DEFAULTS)
    for arg in argv:
        if "=" not in arg:
            fail(f"argument {arg!r} is not key=value (keys: {', '.join(DEFAULTS)})")
        k, v = arg.split("=", 1)
        if k not in DEFAULTS:
            fail(f"unknown option {k!r} (keys: {', '.join(DEFAULTS)})")
        opt[k] = v
    try:
        o = dict(flow=str(opt["flow"]), phi=float(opt["phi"]), n=int(opt["n"]),
                 mu_p=float(opt["mu_p"]), shear_rate=float(opt["shear_rate"]),
                 kappa=float(opt["kappa"]), strain=float(opt["strain"]), seed=int(opt["seed"]),
                 log_term=bool(int(opt["log_term"])),
                 dt=None if opt["dt"] in (None, "") else float(opt["dt"]), out=str(opt["out"]),
                 snapshot_every=int(opt["snapshot_every"]),
                 observable_every=int(opt["observable_every"]), rods=bool(int(opt["rods"])),
                 aspect_ratio=float(opt["aspect_ratio"]), gather=str(opt["gather"]),
                 squeeze=str(opt["squeeze"]),
                 aspect=[float(c) for c in str(opt["aspect"]).split(",")],
                 box=None if opt["box"] in (None, "") else [float(c) for c in
                                                            str(opt["box"]).split(",")])
    except ValueError as e:
        fail(f"bad option value: {e}")
    checks = [("flow", o["flow"] in ("shear", "sinusoidal"), "shear or sinusoidal"),
              ("phi", 0 < o["phi"] <= 0.635, "in (0, 0.635]"),
              ("n", o["n"] >= 2, ">= 2"), ("mu_p", o["mu_p"] >= 0, ">= 0"),
              ("shear_rate", o["shear_rate"] > 0, "> 0"), ("kappa", o["kappa"] > 0, "> 0"),
              ("strain", o["strain"] > 0, "> 0"),
              ("dt", o["dt"] is None or o["dt"] > 0, "> 0"),
              ("squeeze", o["squeeze"] in ("implicit", "explicit"), "implicit or explicit"),
              ("snapshot_every", o["snapshot_every"] >= 0, ">= 0 (0: automatic)"),
              ("observable_every", o["observable_every"] >= 0, ">= 0 (0: automatic)"),
              ("gather", o["gather"] in ("c", "python"), "c or python"),
              ("aspect", len(o["aspect"]) == 3, "three numbers ax,ay,az"),
              ("box", o["box"] is None or len(o["box"]) == 3, "three numbers Lx,Ly,Lz")]
    for name, ok, allowed in checks:
        if not ok:
            fail(f"{name} = {opt[name]} is invalid: must be {allowed}")
    if o["flow"] == "sinusoidal" and o["box"] is None:
        fail("box is required for flow=sinusoidal (e.g. box=10,40,10)")
    return o


def main():
    o = parse(sys.argv[1:])
    import numpy as np

    from yade.wrapper import Omega

    import densus_yade as dy
    from densus_yade import suspension
    from densus_yade.output import H5MDOutput

    O = Omega()
    try:
        runner, flow = suspension.build(
            phi=o["phi"], n=o["n"], mu_p=o["mu_p"],
            shear_rate=o["shear_rate"], kappa=o["kappa"] if o["flow"] == "sinusoidal" else None,
            box=o["box"], aspect=o["aspect"], seed=o["seed"], log_term=o["log_term"], dt=o["dt"],
            rods=o["rods"], aspect_ratio=o["aspect_ratio"], gather=o["gather"],
            squeeze=o["squeeze"], O=O)
    except ValueError as e:  # densus' InputError names the parameter and its range
        fail(str(e))
    rate = flow.max_shear_rate
    steps = int(math.ceil(o["strain"] / (rate * O.dt)))
    snap = o["snapshot_every"] or max(1, int(round(0.05 / (rate * O.dt))))  # every 0.05 strain
    obs = o["observable_every"] or max(1, snap // 10)
    edges = O.cell.hSize
    nb = len([b for b in O.bodies if b.isClump])
    params = dict(flow=flow.name, phi=o["phi"], phi_target=o["phi"], mu_p=o["mu_p"],
                  k_n=suspension.K_N, k_t=suspension.K_T, h_c=1e-3, h_out=0.5,
                  log_term=o["log_term"],
                  Lx=edges[0, 0], Ly=edges[1, 1], Lz=edges[2, 2], radius_small=1.0,
                  radius_large=1.0 if o["rods"] else dy.densus.SIZE_RATIO,
                  dt_limiting="user" if o["dt"] is not None else (
                      "native densus step" if o["squeeze"] == "implicit" else "explicit default"),
                  max_shear_rate=rate, seed=o["seed"],
                  shear_rate=o["shear_rate"] if o["flow"] == "shear" else 0.0,
                  kappa=o["kappa"] if o["flow"] == "sinusoidal" else 0.0,
                  total_strain=o["strain"], total_steps=steps, command=" ".join(sys.argv),
                  integrator=f"yade NewtonIntegrator(damping=0), {o['squeeze']} squeeze",
                  contact="yade Law2_ScGeom_FrictPhys_CundallStrack",
                  hydrodynamics="densus_yade engine (densus kernels)")
    if o["rods"]:
        params.update(rods=True, aspect_ratio=o["aspect_ratio"], n_bodies=nb)
    os.makedirs(os.path.dirname(os.path.abspath(o["out"])), exist_ok=True)
    forces = dy.engine_of(runner)
    out = H5MDOutput(o["out"], forces, flow, snap, obs, params, O=O)
    # After the densus engine (same positions, its lubrication sums), before Newton.
    O.engines = O.engines[:-1] + [out.runner()] + O.engines[-1:]
    n = len(forces.spheres.snapshot().ids)
    print(f"YADE + densus: {n} spheres ({nb} clumps), box {edges[0, 0]:.3g} x {edges[1, 1]:.3g}"
          f" x {edges[2, 2]:.3g}, {flow.name}, max shear rate {rate}, dt {O.dt}, "
          f"{steps} steps, St = {rate * dy.densus.SIZE_RATIO ** 2:.2e}", flush=True)
    t0, c0 = time.time(), time.process_time()
    chunk = max(1, steps // 10)
    done = 0
    while done < steps:
        k = min(chunk, steps - done)
        O.run(k, True)
        done += k
        el, cpu = time.time() - t0, time.process_time() - c0
        print(f"step {O.iter} strain {rate * O.time:.3f} {O.iter / el:.1f} steps/s, "
              f"{cpu / O.iter * 1e6 / n:.2f} us/particle-step (CPU), "
              f"left {el * (steps - done) / done:.0f} s", flush=True)
    out()  # final sample if due
    out.close()
    tm = forces.timers
    tot = time.process_time() - c0
    print(f"densus engine share of the run: gather {tm['gather'] / tot:.1%}, compute "
          f"{tm['compute'] / tot:.1%}, scatter {tm['scatter'] / tot:.1%}")
    import h5py
    with h5py.File(o["out"], "r") as f:
        g = f["observables"]
        strain = g["strain/value"][:]
        keep = strain >= 0.5 * strain[-1]
        for name in ("mu", "viscous_number", "pressure", "contact_number"):
            v = g[name + "/value"][:][keep]
            print(f"{name}: {np.mean(v):.4g} (mean over strain >= {0.5 * strain[-1]:.2f}, "
                  f"{keep.sum()} samples)")
    print(f"wrote {o['out']}")


main()
sys.stdout.flush()
os._exit(0)
