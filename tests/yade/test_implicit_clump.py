# yade -n -x: the implicit squeeze on a YADE clump (a densus rod of 3 spheres) and a free
# sphere, at a step far beyond the explicit limit.
#  1. Sphere on the rod's axis: the impulse moves the clump without turning it, and one step
#     is backward Euler exactly: vn -> vn / (1 + zeta dt (1/M + 1/m)).
#  2. Sphere beside the end member: the impulse also turns the clump; it equals the one the
#     native densus step (to_densus scene, SplitIntegrator + LubricationSplitting) finds for
#     the same state, and momentum and angular momentum change by exactly that impulse.
#  3. A tilted rod (YADE's clump frame and centre, from its grid integration, sit slightly
#     off the rod's geometric ones): the impulse is what backward Euler gives for the
#     velocities YADE's own update produced, J = zeta dt vn_end (members: V + W x arm).
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402
from densus_yade.implicit import _rotation  # noqa: E402

L = 20.0
DT = 0.05


def build(O, sphere_x, rod_v, sphere_v, axis=(1.0, 0.0, 0.0), centre=(6.0, 7.0, 8.0),
          tolerance=1e-3):
    import densus_yade as dy
    from yade import utils
    from yade.minieigenHP import Vector3
    from yade.wrapper import FrictMat, ForceResetter, NewtonIntegrator
    O.reset()
    O.periodic = True
    O.cell.setBox(L, L, L)
    mat = O.materials.append(FrictMat(density=1.0))
    shape = dy.densus.RodShape(n_s=3, spacing=1.0, radius=1.0)
    import numpy as np
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    members = [utils.sphere(list(np.asarray(centre) + k * axis), 1.0, material=mat)
               for k in (-1, 0, 1)]
    cid = O.bodies.appendClumped(members, discretization=10)[0]
    st = O.bodies[cid].state
    props = shape.properties(1.0)
    st.mass = props["mass"]
    # YADE's clump frame is principal; the smallest moment is the axial one.
    order = sorted(range(3), key=lambda d: st.inertia[d])
    moments = [0.0] * 3
    for rank, d in enumerate(order):
        moments[d] = sorted([props["inertia_axial"], props["inertia_transverse"],
                             props["inertia_transverse"]])[rank]
    st.inertia = Vector3(*moments)
    st.vel = Vector3(*rod_v)
    s = O.bodies.append(utils.sphere(list(sphere_x), 1.0, material=mat))
    O.bodies[s].state.vel = Vector3(*sphere_v)
    runner = dy.engine(dy.Lubrication(log_term=False, squeeze="implicit", tolerance=tolerance))
    O.engines = [ForceResetter(), runner, NewtonIntegrator(damping=0)]
    O.dt = DT
    return cid, s, dy.engine_of(runner)


def vec(v):
    import numpy as np
    return np.array([v[0], v[1], v[2]], float)


def check_on_axis(O):
    import numpy as np
    h = 0.005
    cid, s, eng = build(O, [6.0 + 1 + 2 + h, 7.0, 8.0], [0.2, 0.0, 0.0], [0.0, 0.0, 0.0])
    M, m = O.bodies[cid].state.mass, O.bodies[s].state.mass
    # (the nominal gap: YADE places the clump centre to rounding, 1e-13 of the gap)
    zeta = 6 * math.pi * (0.5) ** 2 / h
    O.step()
    V, v = vec(O.bodies[cid].state.vel), vec(O.bodies[s].state.vel)
    want = -0.2 / (1 + zeta * DT * (1 / M + 1 / m))
    ref.close("on axis: backward-Euler vn", v[0] - V[0], want, 1e-10)
    ref.close("on axis: momentum", M * V + m * v, [M * 0.2, 0, 0], 1e-13, 1e-15)
    ref.close("on axis: clump does not turn", vec(O.bodies[cid].state.angVel), np.zeros(3), 0,
              1e-14)
    print(f"zeta dt / m_eff = {zeta * DT * (1 / M + 1 / m):.1f}")


def check_beside(O):
    import numpy as np
    import densus_yade as dy
    densus = dy.densus
    h = 0.03
    n = np.array([0.3, 0.8, 0.0])
    n /= np.linalg.norm(n)
    end = np.array([7.0, 7.0, 8.0])
    cid, s, eng = build(O, end + (2 + h) * n, [0.05, 0.1, -0.02], [-0.1, -0.2, 0.03])
    native = dy.to_densus(O, lubrication=densus.Lubrication(log_term=False),
                          contact=densus.HookeanContact(), drag=False)
    pairs = native.forces[0]
    split = densus.LubricationSplitting(pairs)
    native.integrator = densus.SplitIntegrator(split)
    native.dt = DT
    free = int(np.flatnonzero(np.asarray(native.particles.body) < 0)[0])
    u0 = native.particles.v[free].copy()
    native.run(1)
    # Native impulse from the sphere's velocity change: m du = -J n.
    Jn = [-O.bodies[s].state.mass * np.dot(native.particles.v[free] - u0, n)]
    st = O.bodies[cid].state
    M, m = st.mass, O.bodies[s].state.mass
    V0, v0, L0 = vec(st.vel), vec(O.bodies[s].state.vel), vec(st.angMom)
    O.step()
    _, J = eng.implicit.host.last_pairs()
    if len(J) != 1 or len(Jn) != 1:
        raise AssertionError(f"expected one squeeze pair, got {len(J)} (YADE), {len(Jn)} native")
    ref.close("beside: impulse == native step's", J, Jn, 1e-11)
    if abs(J[0]) < 1e-3:
        raise AssertionError("the impulse is too small to test anything")
    # Force on the sphere (j) is -J n / dt, on the end member +J n / dt.
    V, v, Lc = vec(st.vel), vec(O.bodies[s].state.vel), vec(st.angMom)
    P = J[0] * n
    ref.close("beside: sphere momentum", m * (v - v0), -P, 1e-11)
    ref.close("beside: clump momentum", M * (V - V0), P, 1e-11)
    # The impulse acts at the end member, arm (1, 0, 0) from the centre at the step's start.
    ref.close("beside: clump angular momentum", Lc - L0, np.cross([1.0, 0.0, 0.0], P), 1e-11)
    if np.linalg.norm(vec(st.angVel)) == 0:
        raise AssertionError("the clump did not turn")


def check_tilted(O):
    import numpy as np
    axis = np.array([0.3, 0.5, 0.8])
    axis /= np.linalg.norm(axis)
    n = np.cross(axis, [0.0, 0.0, 1.0])
    n /= np.linalg.norm(n)
    centre = np.array([6.0, 7.0, 8.0])
    end = centre + axis
    h = 0.03
    # Two coupled pairs: Gauss-Seidel passes until converged to rounding.
    cid, s, eng = build(O, end + (2 + h) * n, [0.05, 0.1, -0.02], -0.2 * n, axis, centre,
                        tolerance=1e-13)
    st = O.bodies[cid].state
    x0 = {b.id: vec(b.state.pos) for b in O.bodies}
    o = st.ori
    Q0 = _rotation([o[3], o[0], o[1], o[2]])
    inertia = vec(st.inertia)
    O.step()
    # The angular velocity the solve assumes: YADE's new angular momentum L + dt T through
    # the inertia at the step's start orientation (YADE's own angVel uses the new one on the
    # left, Q(n+1) I^-1 Q(n)^T L: O(dt |W|) apart).
    W = Q0 @ ((Q0.T @ vec(st.angMom)) / inertia)
    pairs, J = eng.implicit.host.last_pairs()
    if len(J) != 2:  # the end and the middle member are within h_out of the sphere
        raise AssertionError(f"expected 2 squeeze pairs, got {len(J)}")

    def velocity(i):
        """YADE's end-of-step velocity of sphere i; members: V + W x arm, with the arm of
        the step's start, as the solve has it (not yet turned by W dt)."""
        b = O.bodies[i]
        if not b.isClumpMember:
            return vec(b.state.vel)
        return vec(st.vel) + np.cross(W, x0[i] - x0[cid])

    want = []
    for i, j in eng.implicit.ids[pairs].tolist():
        d = x0[j] - x0[i]
        gap = np.linalg.norm(d) - 2
        vn = np.dot(velocity(j) - velocity(i), d / np.linalg.norm(d))
        want.append(6 * math.pi * 0.5 ** 2 / gap * DT * vn)
    ref.close("tilted: J = zeta dt vn_end", J, want, 1e-10)
    if np.linalg.norm(W) < 1e-3:
        raise AssertionError("the tilted clump did not turn")


def main():
    from yade.wrapper import Omega
    O = Omega()
    check_on_axis(O)
    check_beside(O)
    check_tilted(O)
    print("implicit squeeze on a clump: backward Euler; impulse == native")


ref.run(main)
