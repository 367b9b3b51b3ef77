# yade -n -j1 -x bench/yade/bench_yade_step.py mode=yade|densus|densus_python n=1000 steps=2000
# Times one YADE step of the paper's suspension (phi 0.55, mu_p 0.2, shear 0.01): YADE alone
# (its contact law only), or with the densus engine (drag + lubrication) gathering the state
# through the C API helper (densus) or a Python loop (densus_python). Prints one JSON line.
import json
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))  # yade execfile: not __file__
ROOT = os.path.join(HERE, "..", "..")
sys.path.insert(0, os.path.join(ROOT, "yade-pkg"))
sys.path.insert(0, os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build")),
                                "python"))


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
    runner, _ = suspension.build(phi=float(opt["phi"]), n=int(opt["n"]), mu_p=0.2,
                                 shear_rate=0.01, hydro=mode != "yade",
                                 gather="python" if mode == "densus_python" else "c", O=O)
    n = len(O.bodies)
    O.run(int(opt["warmup"]), True)
    steps = int(opt["steps"])
    forces = dy.engine_of(runner) if runner is not None else None
    if forces:
        forces.timers = {k: 0.0 for k in forces.timers}
    t0 = time.process_time()
    O.run(steps, True)
    el = time.process_time() - t0
    out = dict(mode=mode, n=n, steps=steps, us_per_particle_step=el / steps / n * 1e6,
               contacts=O.interactions.countReal())
    if forces:
        for k, v in forces.timers.items():
            out[k + "_us_per_particle_step"] = v / steps / n * 1e6
    print("RESULT " + json.dumps(out), flush=True)


main()
sys.stdout.flush()
os._exit(0)
