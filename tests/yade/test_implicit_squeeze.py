# yade -n -x: the implicit squeeze in a YADE scene (Lubrication(squeeze='implicit')).
#  1. A lubricated pair at a step beyond the explicit limit: YADE's steps equal the native
#     densus implicit steps (SplitIntegrator + LubricationSplitting) to rounding, with and
#     without a Stokes drag among the other forces; and an isolated pair with nothing else
#     obeys backward Euler exactly: vn -> vn / (1 + zeta dt (1/m_i + 1/m_j)).
#  2. The same in a sheared cell across the sheared boundary: the impulse is what backward
#     Euler gives for the velocities NewtonIntegrator produced (its affine kick at step 0 and
#     its prevVelGrad . v term included).
#  3. A damped or missing NewtonIntegrator and an aperiodic scene are refused, naming them.
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402

L = 20.0
AI, AJ = 1.0, 1.4
ETA = 1.0


def zeta(h):
    """Squeeze resistance of SPEC §3.2 (h above the plateau)."""
    return 6 * math.pi * ETA * (AI * AJ / (AI + AJ)) ** 2 / h


def yade_pair(O, xi, xj, vi, vj, drag, dt, shear_rate=0.0):
    import densus_yade as dy
    from yade import utils
    from yade.minieigenHP import Matrix3, Vector3
    from yade.wrapper import FrictMat, ForceResetter, NewtonIntegrator
    O.reset()
    O.periodic = True
    O.cell.setBox(L, L, L)
    mat = O.materials.append(FrictMat(density=1.0))
    ids = []
    for x, a, v in ((xi, AI, vi), (xj, AJ, vj)):
        b = utils.sphere(list(x), a, material=mat)
        b.state.vel = Vector3(*v)
        ids.append(O.bodies.append(b))
    if shear_rate:
        O.cell.velGrad = Matrix3(0, shear_rate, 0, 0, 0, 0, 0, 0, 0)
    forces = ([dy.StokesDrag("shear", eta=ETA)] if drag else []) + [
        dy.Lubrication(eta=ETA, log_term=False, squeeze="implicit")]
    runner = dy.engine(*forces)
    O.engines = [ForceResetter(), runner, NewtonIntegrator(damping=0)]
    O.dt = dt
    return ids, dy.engine_of(runner)


def native_pair(xi, xj, vi, vj, drag, dt):
    import densus_yade as dy
    densus = dy.densus
    scene = densus.Scene(densus.Box(L, L, L), densus.SimpleShear(0.0, L), ETA, 1.0)
    scene.particles.add(list(xi), AI, 1.0, 0)
    scene.particles.add(list(xj), AJ, 1.0, 1)
    v = scene.particles.v.copy()
    v[0], v[1] = vi, vj
    scene.particles.v = v
    pairs = densus.PairForces(densus.Lubrication(eta=ETA, log_term=False), None)
    scene.forces = [pairs] + ([densus.StokesDrag()] if drag else [])
    scene.integrator = densus.SplitIntegrator(densus.LubricationSplitting(pairs))
    scene.dt = dt
    return scene


def state(O, ids):
    import numpy as np
    return (np.array([list(O.bodies[i].state.pos) for i in ids]),
            np.array([list(O.bodies[i].state.vel) for i in ids]))


def check_native(O, dt):
    import numpy as np
    n = np.array([0.6, 0.48, 0.64])
    xi = np.array([8.0, 9.0, 9.5])
    xj = xi + (AI + AJ + 0.02) * n
    vi, vj = np.array([0.3, -0.1, 0.2]), np.array([-0.4, 0.2, -0.3])
    for drag in (False, True):
        ids, _ = yade_pair(O, xi, xj, vi, vj, drag, dt)
        scene = native_pair(xi, xj, vi, vj, drag, dt)
        got_v, want_v, got_x, want_x = [], [], [], []
        for step in range(20):
            O.step()
            scene.run(1)
            x, v = state(O, ids)
            got_v.append(v)
            got_x.append(x)
            want_v.append(scene.particles.v.copy())
            want_x.append(scene.particles.x.copy())
        scale = np.abs(np.array(want_v)).max()
        ref.close(f"v over 20 steps (drag={drag})", np.array(got_v), np.array(want_v), 1e-12,
                  1e-13 * scale)
        ref.close(f"x over 20 steps (drag={drag})", np.array(got_x), np.array(want_x), 1e-12)
        d = x[1] - x[0]
        vn = np.dot(v[1] - v[0], d / np.linalg.norm(d))
        if abs(vn) > 0.5 * abs(np.dot(vj - vi, n)):
            raise AssertionError(f"the pair's normal velocity did not relax: {vn}")


def check_backward_euler_pair(O, dt):
    """Isolated pair, no other force: one step is backward Euler along n exactly."""
    import numpy as np
    n = np.array([0.0, 0.6, 0.8])
    h = 0.005
    xi = np.array([5.0, 5.0, 5.0])
    xj = xi + (AI + AJ + h) * n
    vi, vj = np.array([0.1, 0.2, 0.3]), np.array([0.0, -0.3, -0.1])
    ids, eng = yade_pair(O, xi, xj, vi, vj, False, dt)
    mi, mj = (O.bodies[i].state.mass for i in ids)
    z = zeta(h)
    vn0 = np.dot(vj - vi, n)
    O.step()
    _, v = state(O, ids)
    want = vn0 / (1 + z * dt * (1 / mi + 1 / mj))
    ref.close("backward-Euler vn after one step", np.dot(v[1] - v[0], n), want, 1e-12)
    ref.close("tangential velocity unchanged", (v[1] - v[0]) - np.dot(v[1] - v[0], n) * n,
              (vj - vi) - vn0 * n, 1e-12, 1e-15)
    ref.close("momentum conserved", mi * v[0] + mj * v[1], mi * vi + mj * vj, 1e-13, 1e-15)
    print(f"z dt / m_eff = {z * dt * (1 / mi + 1 / mj):.1f} (explicit needs < 2)")
    if z * dt * (1 / mi + 1 / mj) < 20:
        raise AssertionError("the test step is not beyond the explicit limit")


def check_sheared(O, dt):
    """Pair across the sheared (y) boundary; the backward-Euler relation is checked on the
    velocities YADE produced, J = zeta dt (vn_end + image velocity), at steps 0 and 1."""
    import numpy as np
    rate = 0.2
    n = np.array([0.3, 0.9, math.sqrt(1 - 0.09 - 0.81)])
    h = 0.04
    xi = np.array([7.0, L - 1.0, 6.0])
    xj = xi + (AI + AJ + h) * n  # above the cell top: its image below is the partner
    vi, vj = np.array([0.05, 0.1, 0.0]), np.array([0.1, -0.2, 0.05])
    ids, eng = yade_pair(O, xi, xj, vi, vj, False, dt, shear_rate=rate)
    for step in range(2):
        x0, _ = state(O, ids)
        d = x0[1] - x0[0]
        hgap = np.linalg.norm(d) - AI - AJ
        nn = d / np.linalg.norm(d)
        O.step()
        _, v = state(O, ids)
        pairs, J = eng.implicit.host.last_pairs()
        if len(J) != 1:
            raise AssertionError(f"expected one squeeze pair, got {len(J)}")
        # J = zeta dt (u_j - u_i).n_ij is symmetric in i, j. The pair is one body over the
        # other in the unwrapped YADE frame (same image), so the relative velocity is the
        # plain difference.
        vn = np.dot(v[1] - v[0], nn)
        ref.close(f"sheared step {step}: J = zeta dt vn_end", J[0],
                  zeta(hgap) * dt * vn, 1e-11)


def check_errors(O):
    """What the solve assumes of the scene, refused with the YADE object named."""
    import numpy as np
    from yade.wrapper import ForceResetter, NewtonIntegrator
    xi = np.array([5.0, 5.0, 5.0])
    xj = xi + np.array([AI + AJ + 0.1, 0.0, 0.0])
    cases = [(lambda: NewtonIntegrator(damping=0.2), True, "NewtonIntegrator.damping = 0.2"),
             (None, True, "has 0 NewtonIntegrator"),
             (lambda: NewtonIntegrator(damping=0), False, "O.periodic is False")]
    for newton, periodic, want in cases:
        _, eng = yade_pair(O, xi, xj, np.zeros(3), np.zeros(3), False, 0.01)
        O.periodic = periodic
        O.engines = [ForceResetter()] + ([newton()] if newton else [])
        try:
            eng.step()  # the engine's Python side directly (a PyRunner would print the error)
        except ValueError as e:
            print(f"refused: {e}")
            if want not in str(e) or "squeeze='implicit'" not in str(e):
                raise AssertionError(f"error does not say {want!r}: {e}") from e
        else:
            raise AssertionError(f"not refused: {want}")


def main():
    from yade.wrapper import Omega
    O = Omega()
    dt = 0.05  # zeta dt (1/m_i + 1/m_j) = 5 at h = 0.02: explicit integration is unstable
    check_backward_euler_pair(O, dt)
    check_native(O, dt)
    check_sheared(O, dt)
    check_errors(O)
    print("implicit squeeze: YADE step == native implicit step; backward Euler holds")


ref.run(main)
