# Plane Couette flow of the paper's suspension between two moving YADE walls: what only the
# YADE path can run (native densus has no plane walls). YADE does the contacts, with the
# walls too (Ig2_Box_Sphere_ScGeom, Law2_ScGeom_FrictPhys_CundallStrack) and the integration;
# the densus engine adds the Stokes drag relative to the streaming flow, linear between the
# walls (U_x = -V at the lower wall, +V at the upper), the sphere-sphere lubrication and the
# sphere-wall lubrication (the pair terms with one radius infinite). Output in the densus
# H5MD layout with a native wall run's wall stresses and drag, read by `densus-analyze
# profiles`; couette_balance.py checks the momentum balance between the walls.
#
#   yade -n -j1 -x yade-pkg/examples/couette_walls.py phi=0.5 n=800 strain=6 \
#        out=runs/couette_walls.h5
#   build/analysis/densus-analyze profiles runs/couette_walls.h5 --bin-width 1 --t-start 10 \
#        --csv prof.csv
#
# The cell is periodic in x, y and z with the walls inside it: YADE has no cell periodic in
# two directions only, and the densus layout is a periodic box. The walls are each a layer
# of 3 x 3 YADE Box tiles (smooth), inset `margin` from the y boundaries so that nothing
# meets across them: YADE 2023.02a's periodic collider hangs on a Wall that touches a sphere
# and misses a Box as large as the period, but handles bodies under half the period. The
# packing is densus' periodic one in a box of the gap's height with the spheres that would
# cut a wall left out, packed denser by what the cut removes so that phi between the walls
# is the one asked for.
#
# Options (key=value): phi (0, 0.55] (between the walls, to ~2 %), n >= 10 (spheres of the
# packing before the walls cut),
# aspect_y > 0 (gap / Lx of the packing), mu_p >= 0, shear_rate > 0 (2 V / gap), strain > 0,
# seed, log_term (0|1: the log shear terms, sphere-sphere and sphere-wall; default 1, SPEC's),
# dt > 0 (default 0.9 x the explicit sphere-wall limit), margin > 1.4 + 0.5 (wall inset),
# snapshot_every, observable_every, out.
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))  # yade execfile: not __file__
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(HERE, "..", "..",
                                                                               "build")), "python"))

DEFAULTS = dict(phi=0.5, n=400, aspect_y=1.5, mu_p=0.2, shear_rate=0.2, strain=1.5, seed=1,
                log_term=1, dt=None, margin=2.0, snapshot_every=0, observable_every=0,
                out="couette_walls.h5")
TILES = 3  # tiles per wall along x and along z (each under half the period)
THICKNESS = 1.0  # of a wall tile


def fail(msg):
    print(f"couette_walls.py: error: {msg}", file=sys.stderr)
    sys.stderr.flush()
    os._exit(2)


def parse(argv):
    opt = dict(DEFAULTS)
    for arg in argv:
        k, sep, v = arg.partition("=")
        if not sep or k not in DEFAULTS:
            fail(f"argument {arg!r} is not key=value with a key of: {', '.join(DEFAULTS)}")
        opt[k] = v
    try:
        o = {k: (None if opt[k] in (None, "") else type_(opt[k])) for k, type_ in
             dict(phi=float, n=int, aspect_y=float, mu_p=float, shear_rate=float, strain=float,
                  seed=int, log_term=int, dt=float, margin=float, snapshot_every=int,
                  observable_every=int,
                  out=str).items()}
    except ValueError as e:
        fail(f"bad option value: {e}")
    checks = [("phi", 0 < o["phi"] <= 0.55, "in (0, 0.55]"), ("n", o["n"] >= 10, ">= 10"),
              ("aspect_y", o["aspect_y"] > 0, "> 0"), ("mu_p", o["mu_p"] >= 0, ">= 0"),
              ("shear_rate", o["shear_rate"] > 0, "> 0"), ("strain", o["strain"] > 0, "> 0"),
              ("log_term", o["log_term"] in (0, 1), "0 or 1"),
              ("dt", o["dt"] is None or o["dt"] > 0, "> 0"),
              ("margin", o["margin"] > 1.9, "> 1.9 (largest radius 1.4 + h_out 0.5)"),
              ("snapshot_every", o["snapshot_every"] >= 0, ">= 0 (0: automatic)"),
              ("observable_every", o["observable_every"] >= 0, ">= 0 (0: automatic)")]
    for name, ok, allowed in checks:
        if not ok:
            fail(f"{name} = {opt[name]} is invalid: must be {allowed}")
    return o


def cut_packing(densus, phi, n, aspect_y, seed):
    """densus' periodic packing with the spheres that would cut a wall (at y = 0 and y = Ly
    of the packing's box) left out: (packing, kept). Packed once at `phi`, then again at the
    phi that the cut brings to `phi` (the cut removes ~2 <a> / gap of the spheres)."""
    import numpy as np

    def cut(phi_pack):
        pack = densus.random_packing(phi=phi_pack, n=n, aspect=[1.0, aspect_y, 1.0], seed=seed)
        a, y = np.asarray(pack.radius), np.asarray(pack.x)[:, 1]
        keep = (y >= a) & (y <= pack.box.edges[1] - a)
        return pack, keep, float(np.sum(4 / 3 * math.pi * a[keep] ** 3) / np.prod(pack.box.edges))

    pack, keep, got = cut(phi)
    phi_pack = min(phi * phi / got, 0.6)
    return cut(phi_pack)[:2] if phi_pack > phi else (pack, keep)


def build(o, O):
    """The scene in O: cell, walls, spheres, engines; returns (runner, flow, geometry)."""
    import numpy as np
    from yade import utils
    from yade.minieigenHP import Vector3
    from yade.wrapper import (Bo1_Box_Aabb, Bo1_Sphere_Aabb, ForceResetter, Ig2_Box_Sphere_ScGeom,
                              Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                              Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                              NewtonIntegrator)

    import densus_yade as dy
    from densus_yade import suspension

    pack, keep = cut_packing(dy.densus, o["phi"], o["n"], o["aspect_y"], o["seed"])
    lx, gap, lz = pack.box.edges
    m = o["margin"]
    ly = gap + 2 * m
    O.reset()
    O.periodic = True
    O.cell.setBox(lx, ly, lz)
    radius = np.asarray(pack.radius)
    mats = suspension.materials(O, list(radius), mu_p=o["mu_p"])
    x = np.asarray(pack.x)[keep] + np.array([0.0, m, 0.0])
    suspension.add_spheres(O, x, radius[keep], mats)
    rate = o["shear_rate"]
    V = 0.5 * rate * gap
    flow = dy.densus.CouetteFlow(V, m, m + gap)  # U_x = rate (y - ly/2): -V, +V at the walls
    for b in O.bodies:  # start in the streaming flow
        b.state.vel = Vector3(rate * (b.state.pos[1] - 0.5 * ly), 0, 0)
    wall_mat = mats[min(mats)]
    walls = ([], [])  # YADE ids of the bottom and the top wall's tiles
    for side, yc, u in ((0, m - 0.5 * THICKNESS, -V), (1, m + gap + 0.5 * THICKNESS, V)):
        for i in range(TILES):
            for k in range(TILES):
                t = utils.box(((i + 0.5) * lx / TILES, yc, (k + 0.5) * lz / TILES),
                              (0.5 * lx / TILES, 0.5 * THICKNESS, 0.5 * lz / TILES),
                              fixed=True, material=wall_mat)
                t.state.vel = Vector3(u, 0, 0)
                walls[side].append(O.bodies.append(t))
    lub = dy.Lubrication(log_term=bool(o["log_term"]), squeeze="explicit", walls=True)
    runner = dy.engine(dy.StokesDrag(flow), lub, O=O)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                                 [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 runner, NewtonIntegrator(damping=0, label="newton")]
    rho, a_min = 1.0, float(radius.min())
    O.dt = o["dt"] or 0.9 * dy.kernels.wall_lubrication_time_step(a_min, rho,
                                                                  log_term=lub.params["log_term"])
    phi_gap = float(np.sum(4 / 3 * math.pi * radius[keep] ** 3) / (lx * gap * lz))
    geom = dict(gap=gap, y_bottom=m, y_top=m + gap, wall_speed=V, phi_gap=phi_gap,
                walls=walls, lx=lx, ly=ly, lz=lz)
    return runner, flow, geom


def main():
    o = parse(sys.argv[1:])
    from yade.wrapper import Omega

    import densus_yade as dy
    from densus_yade import suspension
    from densus_yade.output import H5MDOutput

    O = Omega()
    try:
        runner, flow, g = build(o, O)
    except ValueError as e:  # densus' InputError names the parameter and its range
        fail(str(e))
    rate = o["shear_rate"]
    steps = int(math.ceil(o["strain"] / (rate * O.dt)))
    snap = o["snapshot_every"] or max(1, int(round(0.05 / (rate * O.dt))))  # every 0.05 strain
    obs = o["observable_every"] or max(1, snap // 10)
    params = dict(phi=g["phi_gap"], phi_target=o["phi"], mu_p=o["mu_p"],
                  k_n=suspension.K_N, k_t=suspension.K_T, h_c=1e-3, h_out=0.5,
                  log_term=bool(o["log_term"]),
                  Lx=g["lx"], Ly=g["ly"], Lz=g["lz"], radius_small=1.0,
                  radius_large=dy.densus.SIZE_RATIO, dt_limiting="explicit sphere-wall squeeze",
                  max_shear_rate=rate, seed=o["seed"], shear_rate=0.0, total_strain=o["strain"],
                  total_steps=steps, command=" ".join(sys.argv), walls="couette",
                  boundary="yade walls: smooth Box tiles moving at -wall_speed (y < y_bottom) "
                           "and +wall_speed (y > y_top) along x",
                  gap=g["gap"], y_bottom=g["y_bottom"], y_top=g["y_top"], phi_gap=g["phi_gap"],
                  wall_speed=g["wall_speed"],
                  integrator="yade NewtonIntegrator(damping=0), explicit squeeze",
                  contact="yade Law2_ScGeom_FrictPhys_CundallStrack (walls: Ig2_Box_Sphere_ScGeom)",
                  hydrodynamics="densus_yade engine (densus kernels), sphere-wall lubrication")
    os.makedirs(os.path.dirname(os.path.abspath(o["out"])), exist_ok=True)
    forces = dy.engine_of(runner)
    out = H5MDOutput(o["out"], forces, flow, snap, obs, params, O=O, walls=g["walls"])
    O.engines = O.engines[:-1] + [out.runner()] + O.engines[-1:]
    n = len(forces.spheres.snapshot().ids)
    print(f"YADE + densus Couette: {n} spheres between walls {g['gap']:.3g} apart (phi "
          f"{g['phi_gap']:.3f}), walls at +-{g['wall_speed']:.3g}, cell {g['lx']:.3g} x "
          f"{g['ly']:.3g} x {g['lz']:.3g}, dt {O.dt:.3g}, {steps} steps", flush=True)
    t0 = time.process_time()
    chunk = max(1, steps // 5)
    while O.iter < steps:
        O.run(min(chunk, steps - O.iter), True)
        cpu = time.process_time() - t0
        print(f"step {O.iter} strain {rate * O.time:.3f} CPU {cpu:.0f} s", flush=True)
    out()
    out.close()
    summarise(out.wall_samples)
    print(f"wrote {o['out']}")


def summarise(samples):
    """The walls' mean stresses and the drag per wall area over the run's second half (a
    steady state: tau_bottom + tau_top = drag per area)."""
    import numpy as np
    t = np.array([s[0] for s in samples])
    late = t >= 0.5 * t[-1]
    b, top, d = (np.mean([s[k] for s, keep in zip(samples, late) if keep], axis=0)
                 for k in (1, 2, 3))
    print(f"second half ({int(late.sum())} samples): wall shear stress bottom {b[0]:.4g}, top "
          f"{top[0]:.4g} (sum {b[0] + top[0]:.4g}, drag per area {d[0]:.4g}); normal stress "
          f"bottom {b[1]:.4g}, top {top[1]:.4g}")


main()
sys.stdout.flush()
os._exit(0)
