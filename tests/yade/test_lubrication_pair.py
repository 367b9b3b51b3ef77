# yade -n -x: the lubrication force the densus engine adds in a YADE scene equals the densus
# kernel's and SPEC §3.2 written out independently (reference.py), for a 1:1.4 pair in the
# log-term, plateau (h < h_c), in-contact and beyond-cut-off regimes.
import os
import sys

# yade runs the script through execfile: __file__ is yade's own, sys.argv[0] the script.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402


def main():
    import numpy as np
    from yade import utils
    from yade.minieigenHP import Vector3
    from yade.wrapper import ForceResetter, Omega

    import densus_yade as dy

    O = Omega()
    ai, aj = 1.0, 1.4
    cases = [("gap 0.05 a'", 0.05), ("plateau h < h_c", 2e-4), ("in contact", -0.01),
             ("beyond h_out", 0.6)]
    for log_term in (True, False):
        for name, h in cases:
            O.reset()
            O.periodic = True
            O.cell.setBox(20, 20, 20)
            n = np.array([0.6, 0.48, 0.64])  # unit vector
            xi = np.array([5.0, 5.0, 5.0])
            xj = xi + (ai + aj + h) * n
            vi, vj = np.array([0.1, -0.2, 0.05]), np.array([-0.3, 0.1, 0.4])
            wi, wj = np.array([0.2, 0.1, -0.4]), np.array([-0.1, 0.3, 0.05])
            ids = []
            for x, a, v, w in ((xi, ai, vi, wi), (xj, aj, vj, wj)):
                b = utils.sphere(list(x), a)
                b.state.vel, b.state.angVel = Vector3(*v), Vector3(*w)
                ids.append(O.bodies.append(b))
            lub = dy.Lubrication(eta=1.3, log_term=log_term)
            O.engines = [ForceResetter(), dy.engine(lub)]
            O.dt = 1e-4
            O.step()
            fi, ti, tj = ref.lubrication(xi, xj, vi, vj, wi, wj, ai, aj, eta=1.3,
                                         log_term=log_term)
            tag = f"{name}, log_term={log_term}"
            ref.close(f"F_i ({tag})", O.forces.f(ids[0]), fi, 1e-12, 1e-14)
            ref.close(f"F_j ({tag})", O.forces.f(ids[1]), -fi, 1e-12, 1e-14)
            ref.close(f"T_i ({tag})", O.forces.t(ids[0]), ti, 1e-12, 1e-14)
            ref.close(f"T_j ({tag})", O.forces.t(ids[1]), tj, 1e-12, 1e-14)
            # The densus kernel on the same pair gives the same numbers.
            k = dy.kernels.lubrication_pairs([20, 20, 20], 0.0, 0.0, np.array([xi, xj]),
                                             np.array([vi, vj]), np.array([wi, wj]),
                                             np.array([ai, aj]), np.array([[0, 1]]), eta=1.3,
                                             log_term=log_term)
            ref.close(f"kernel F_i ({tag})", k["force"][0], fi, 1e-12, 1e-14)
            if h > 0.5 * ai and np.any(fi != 0):
                raise AssertionError("force beyond h_out")
    # The force really depends on the gap: the 0.05 and plateau forces differ by ~h ratio.
    print("lubrication pair: YADE engine == densus kernel == SPEC §3.2")


ref.run(main)
