# yade -n -x: YADE -> densus -> YADE keeps the state. A sheared periodic YADE scene with free
# spheres (unwrapped, some far outside the cell) and a 3-sphere rod clump, random velocities
# and spins, goes to densus (to_densus) and straight back (from_densus): positions,
# velocities, spins and the clump's orientation come back to rounding. Then densus runs it
# 200 steps and YADE continues: contacts are found again and the cell's shear moved on by
# gammadot Ly t.
import os
import sys

# yade runs the script through execfile: __file__ is yade's own, sys.argv[0] the script.
sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402


def state(O):
    out = []
    for b in O.bodies:
        s = b.state
        out.append(list(s.pos) + list(s.vel) + list(s.angVel) + list(s.ori))
    return out


def main():
    import numpy as np
    from yade import utils
    from yade.minieigenHP import Matrix3, Quaternion, Vector3
    from yade.wrapper import Omega

    import densus_yade as dy
    from densus_yade import suspension

    O = Omega()
    rng = np.random.default_rng(3)
    O.reset()
    O.periodic = True
    L = (12.0, 14.0, 12.0)
    O.cell.setBox(*L)
    g = 0.02
    h = O.cell.hSize
    h[0, 1] = 5.3
    O.cell.hSize = h
    O.cell.velGrad = Matrix3(0, g, 0, 0, 0, 0, 0, 0, 0)
    mats = suspension.materials(O, [1.0, 1.4], mu_p=0.2)
    centres = [(2, 2, 2), (6, 2.5, 6), (9.5, 7, 3), (3, 11, 9), (8, 12.5, 9.5), (2.5, 7, 6)]
    for k, c in enumerate(centres):
        a = 1.0 if k % 2 else 1.4
        sy = k % 3 - 1  # whole cells away (YADE never wraps): x shifts with the shear
        b = utils.sphere([c[0] + 12 * (k - 2) + 5.3 * sy, c[1] + 14 * sy, c[2]], a,
                         material=mats[a])
        b.state.vel = Vector3(*rng.normal(size=3) * 0.1)
        b.state.angVel = Vector3(*rng.normal(size=3) * 0.1)
        O.bodies.append(b)
    axis = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    c = np.array([6.0, 8.0, 9.0])
    members = [utils.sphere(list(c + (k - 1) * axis), 1.0, material=mats[1.0])
               for k in range(3)]
    cid = O.bodies.appendClumped(members)[0]
    st = O.bodies[cid].state
    st.vel, st.angVel = Vector3(0.01, -0.02, 0.03), Vector3(0.05, 0.01, -0.02)
    st.ori = Quaternion(Vector3(0.3, 0.4, 0.5).normalized(), 0.7) * st.ori
    before = state(O)
    # members follow the clump when YADE steps; compare the clump and free spheres
    scene = dy.to_densus(O, lubrication=dy.densus.Lubrication(log_term=False))
    if len(scene.bodies) != 1 or len(scene.particles) != 9:
        raise AssertionError(f"expected 1 rod + 9 spheres, got {len(scene.bodies)}, "
                             f"{len(scene.particles)}")
    ref.close("rod mass", scene.bodies.mass[0], st.mass, 1e-12)
    dy.from_densus(scene, O, clear_interactions=False)
    after = state(O)
    for b, s0, s1 in zip(O.bodies, before, after):
        if b.isClumpMember:
            continue
        ref.close(f"body {b.id} pos, vel, angVel, ori", s1, s0, 1e-12, 1e-12)

    # densus runs it (sorting its particles in memory, which from_densus must undo by id),
    # YADE goes on.
    scene.choose_time_step()
    scene.sort_every = 50
    scene.run(200)
    if np.array_equal(scene.particles.id, np.arange(len(scene.particles))):
        raise AssertionError("the sort did not reorder the particles: the test checks nothing")
    off0 = O.cell.hSize[0, 1]
    dy.from_densus(scene, O)
    ref.close("cell shear advanced", O.cell.hSize[0, 1] - off0, g * L[1] * scene.time, 1e-12)
    x_d = scene.particles.x[np.argsort(scene.particles.id)]
    for k, b in enumerate([b for b in O.bodies if not b.isClump and not b.isClumpMember]):
        # YADE's position is an image of densus' wrapped one.
        p = np.array(b.state.pos)
        H = np.array([[L[0], O.cell.hSize[0, 1], 0], [0, L[1], 0], [0, 0, L[2]]])
        frac = np.linalg.solve(H, p - np.array(x_d[k]))
        ref.close(f"sphere {b.id} is an image of densus'", frac, np.round(frac), 0, 1e-9)
    O.engines = suspension.yade_engines(O, None)
    O.dt = scene.dt
    O.run(5, True)


ref.run(main)
