# yade -n -j1 -x bench/yade/bench_yade_step.py mode=yade|yade_lub|densus|densus_python|
#     densus_implicit n=1000 steps=2000
# Times one YADE step of the paper's suspension (phi 0.55, mu_p 0.2, shear 0.01): YADE alone
# (its contact law only; yade_lub: with YADE's own implicit lubrication law and linear drag,
# at the implicit step), or with the densus engine (drag + lubrication) gathering the state
# through the C API helper (densus), a Python loop (densus_python), or with the implicit
# squeeze at native densus' step (densus_implicit). Prints one JSON line (with dt).
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))  # yade execfile: not __file__
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "yade-pkg"))
sys.path.insert(0, os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build")),
                                "python"))


def yade_lubrication(O):
    """YADE's own suspension model in place of densus': Law2_ScGeom_ImplicitLubricationPhys
    (implicit normal lubrication with roughness eps = h_c, Hookean contact; tangential, roll
    and twist lubrication off as the log term here) on pairs detected up to a gap of half the
    sum of radii, and YADE's LinearDragEngine (translational Stokes drag) relative to the
    cell's streaming velocity, at the same (native densus implicit) time step."""
    from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, Ig2_Sphere_Sphere_ScGeom,
                              InsertionSortCollider, InteractionLoop,
                              Ip2_FrictMat_FrictMat_LubricationPhys,
                              Law2_ScGeom_ImplicitLubricationPhys, LinearDragEngine,
                              NewtonIntegrator)
    law = Law2_ScGeom_ImplicitLubricationPhys(activateTangencialLubrication=False,
                                              activateRollLubrication=False,
                                              activateTwistLubrication=False)
    O.engines = [ForceResetter(),
                 InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.5)]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=1.5)],
                                 [Ip2_FrictMat_FrictMat_LubricationPhys(eta=1.0, eps=1e-3)],
                                 [law]),
                 LinearDragEngine(nu=1.0, ids=[b.id for b in O.bodies]),
                 NewtonIntegrator(damping=0)]


def main():
    opt = dict(mode="densus", n="1000", steps="2000", warmup="200", phi="0.55")
    for a in sys.argv[1:]:
        k, v = a.split("=", 1)
        opt[k] = v
    from yade.wrapper import Omega

    import densus_yade as dy
    from densus_yade import suspension
    O = Omega()
    mode = opt["mode"]
    implicit = mode in ("densus_implicit", "yade_lub")
    runner, _ = suspension.build(phi=float(opt["phi"]), n=int(opt["n"]), mu_p=0.2,
                                 shear_rate=0.01, hydro=mode.startswith("densus"),
                                 gather="python" if mode == "densus_python" else "c",
                                 squeeze="implicit" if implicit else "explicit", O=O)
    if mode == "yade_lub":
        yade_lubrication(O)
    n = len(O.bodies)
    O.run(int(opt["warmup"]), True)
    steps = int(opt["steps"])
    forces = dy.engine_of(runner) if runner is not None else None
    if forces:
        forces.timers = {k: 0.0 for k in forces.timers}
    t0 = time.process_time()
    O.run(steps, True)
    el = time.process_time() - t0
    vmax = max(abs(c) for b in O.bodies for c in b.state.vel)
    out = dict(mode=mode, n=n, steps=steps, us_per_particle_step=el / steps / n * 1e6,
               contacts=O.interactions.countReal(), dt=O.dt, max_velocity=vmax)
    if forces:
        for k, v in forces.timers.items():
            out[k + "_us_per_particle_step"] = v / steps / n * 1e6
    print("RESULT " + json.dumps(out), flush=True)


main()
sys.stdout.flush()
os._exit(0)
