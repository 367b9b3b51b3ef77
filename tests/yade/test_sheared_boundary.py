# yade -n -x: a lubricated pair that meets across the sheared boundary of a YADE periodic
# cell (O.cell.velGrad simple shear, hSize[0,1] = accumulated offset): the densus engine finds
# it through the Lees-Edwards image (x shifted by hSize[0,1], velocity by gammadot Ly) and
# adds SPEC §3.2's force, also when YADE's positions are far outside the cell (never wrapped).
import os
import sys

# yade runs the script through execfile: __file__ is yade's own, sys.argv[0] the script.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402


def main():
    import numpy as np
    from yade import utils
    from yade.minieigenHP import Matrix3, Vector3
    from yade.wrapper import ForceResetter, Omega

    import densus_yade as dy

    O = Omega()
    L = np.array([12.0, 10.0, 8.0])
    g = 0.3
    ai, aj = 1.0, 1.4
    for offset, shift in ((3.7, (0, 0, 0)), (27.9, (2, -3, 1))):
        O.reset()
        O.periodic = True
        O.cell.setBox(*L)
        h = O.cell.hSize
        h[0, 1] = offset
        O.cell.hSize = h
        O.cell.velGrad = Matrix3(0, g, 0, 0, 0, 0, 0, 0, 0)
        H = np.array([[L[0], offset, 0], [0, L[1], 0], [0, 0, L[2]]])
        # i near the top, j near the bottom: j's image above (j + second cell edge) is close.
        xi = np.array([6.0, 9.2, 4.0])
        n = np.array([0.3, 0.9, np.sqrt(1 - 0.09 - 0.81)])
        x_img = xi + (ai + aj + 0.03) * n
        xj = x_img - H[:, 1]
        vi, wi = np.array([0.05, 0.02, -0.01]), np.array([0.1, -0.2, 0.3])
        vj_img, wj = np.array([-0.02, -0.04, 0.03]), np.array([0.0, 0.15, -0.1])
        vj = vj_img - np.array([g * L[1], 0, 0])  # the image moves with +gammadot Ly
        # YADE never wraps: move both spheres by whole cells (and their lab velocities).
        s = np.array(shift, float)
        pi_, pj_ = xi + H @ s, xj + H @ s
        vi_, vj_ = vi + np.array([g * L[1] * s[1], 0, 0]), vj + np.array([g * L[1] * s[1], 0, 0])
        ids = []
        for x, a, v, w in ((pi_, ai, vi_, wi), (pj_, aj, vj_, wj)):
            b = utils.sphere(list(x), a)
            b.state.vel, b.state.angVel = Vector3(*v), Vector3(*w)
            ids.append(O.bodies.append(b))
        O.engines = [ForceResetter(), dy.engine(dy.Lubrication(log_term=True))]
        O.dt = 1e-5
        O.step()
        fi, ti, tj = ref.lubrication(xi, x_img, vi, vj_img, wi, wj, ai, aj)
        if np.linalg.norm(fi) < 1e-2:
            raise AssertionError("test set-up: the pair force should be sizeable")
        tag = f"offset {offset}, shifted by cells {shift}"
        ref.close(f"F_i ({tag})", O.forces.f(ids[0]), fi, 1e-9, 1e-12)
        ref.close(f"F_j ({tag})", O.forces.f(ids[1]), -fi, 1e-9, 1e-12)
        ref.close(f"T_i ({tag})", O.forces.t(ids[0]), ti, 1e-9, 1e-12)
        ref.close(f"T_j ({tag})", O.forces.t(ids[1]), tj, 1e-9, 1e-12)


ref.run(main)
