# yade -n -x: sphere-wall lubrication from the densus engine against YADE's Wall, Facet and
# Box bodies: a sphere approaching a wall at speed v feels 6 pi eta a^2 v / h; a sliding
# wall's log shear and torque; the wall body gets minus the sphere's force; the extent of a
# facet and of a box face; the explicit step limit's error.
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402


def step_once(O, bodies, lub, dt=1e-5):
    """A scene of the given bodies with the densus engine only; one step from rest."""
    import densus_yade as dy
    from yade.wrapper import ForceResetter
    O.reset()
    ids = [O.bodies.append(b) for b in bodies]
    runner = dy.engine(lub)
    O.engines = [ForceResetter(), runner]
    O.dt = dt
    O.step()
    return ids, dy.engine_of(runner)


def main():
    import numpy as np
    from yade import utils
    from yade.minieigenHP import Vector3
    from yade.wrapper import Omega

    import densus_yade as dy

    O = Omega()
    eta, a = 1.3, 1.2
    # Squeeze: a sphere above a Wall (plane y = 2), moving towards it at v.
    for h_rel in (0.3, 0.05, 0.005):
        h, v = h_rel * a, 0.4
        s = utils.sphere((1.0, 2.0 + a + h, -3.0), a)
        s.state.vel = Vector3(0, -v, 0)
        w = utils.wall(2.0, axis=1, sense=0)
        (sid, wid), eng = step_once(O, [s, w], dy.Lubrication(eta=eta, log_term=False))
        want = 6 * np.pi * eta * a * a * v / h
        ref.close(f"squeeze h = {h_rel} a", O.forces.f(sid), [0, want, 0], 1e-10)
        ref.close(f"wall force h = {h_rel} a", O.forces.f(wid), [0, -want, 0], 1e-10)
        assert eng.last["Walls"]["pairs"] == 1
    # Beyond h_out a: nothing; with walls=False: nothing.
    s = utils.sphere((0, a + 0.51 * a, 0), a)
    s.state.vel = Vector3(0, -1, 0)
    (sid, _), _ = step_once(O, [s, utils.wall(0.0, axis=1)], dy.Lubrication(log_term=False))
    ref.close("beyond h_out", O.forces.f(sid), [0, 0, 0], 0, 0)
    s = utils.sphere((0, a + 0.1, 0), a)
    s.state.vel = Vector3(0, -1, 0)
    (sid, _), _ = step_once(O, [s, utils.wall(0.0, axis=1)], dy.Lubrication(walls=False))
    ref.close("walls=False", O.forces.f(sid), [0, 0, 0], 0, 0)

    # Shear: the Wall below (plane y = 0) slides at +U under a sphere at rest: the sphere is
    # dragged along +x and turned so that its bottom follows the wall (spin about +z).
    h, U = 0.02 * a, 0.7
    s = utils.sphere((0.5, a + h, 0.2), a)
    w = utils.wall(0.0, axis=1, sense=1)
    w.state.vel = Vector3(U, 0, 0)
    (sid, wid), _ = step_once(O, [s, w], dy.Lubrication(eta=eta, log_term=True))
    c = 6 * np.pi * eta * a * 8 / 15 * np.log(a / h)
    ref.close("shear force", O.forces.f(sid), [c * U, 0, 0], 1e-12)
    ref.close("shear torque", O.forces.t(sid), [0, 0, a * c * U], 1e-12)
    ref.close("wall force = -sphere's", O.forces.f(wid), [-c * U, 0, 0], 1e-12)
    # the wall's torque about its pos (0, 0, 0): contact point (0.5, 0, 0.2), force -c U x^
    ref.close("wall torque", O.forces.t(wid), np.cross([0.5, 0, 0.2], [-c * U, 0, 0]), 1e-12)

    # Facet: its plane, for spheres projecting inside the triangle only (either side).
    tri = [(0, 0, 0), (4, 0, 0), (0, 0, 4)]  # in the plane y = 0
    for x, inside in (((1.0, -(a + 0.1), 1.0), True), ((3.5, a + 0.1, 3.5), False)):
        s = utils.sphere(x, a)
        s.state.vel = Vector3(0, -np.sign(x[1]) * 0.3, 0)
        (sid, fid), _ = step_once(O, [s, utils.facet(tri)], dy.Lubrication(log_term=False))
        want = np.sign(x[1]) * 6 * np.pi * a * a * 0.3 / 0.1 if inside else 0.0
        ref.close(f"facet, inside={inside}", O.forces.f(sid), [0, want, 0], 1e-10)
        ref.close(f"facet body, inside={inside}", O.forces.f(fid), [0, -want, 0], 1e-10)

    # A facet whose vertices are collinear has no plane: refused, naming the body.
    O.reset()
    O.bodies.append(utils.sphere((1.0, a + 0.1, 1.0), a))
    O.bodies.append(utils.facet([(0, 0, 0), (1, 0, 0), (2, 0, 0)]))
    O.dt = 1e-5
    try:
        # the engine's Python side directly (a PyRunner would print the error)
        dy.engine_of(dy.engine(dy.Lubrication(log_term=False))).step()
    except ValueError as e:
        if "O.bodies[1] is a Facet without a plane" not in str(e):
            raise AssertionError(f"error does not name the facet: {e}") from e
        print("refused:", e)
    else:
        raise AssertionError("a facet with collinear vertices was accepted")

    # Box: its faces, for spheres outside projecting inside a face.
    for x, want_axis in (((0.3, 1.0 + a + 0.1, 0.2), 1), ((-2.0 - a - 0.1, 0.5, 0.4), 0),
                         ((2.0 + a + 0.05, 1.0 + a + 0.05, 0.0), None)):
        s = utils.sphere(x, a)
        n = np.zeros(3)
        if want_axis is not None:
            n[want_axis] = np.sign(x[want_axis])
        s.state.vel = Vector3(*(-0.3 * n))
        box = utils.box((0, 0, 0), (2.0, 1.0, 1.5), fixed=True)
        (sid, bid), _ = step_once(O, [s, box], dy.Lubrication(log_term=False))
        want = 6 * np.pi * a * a * 0.3 / 0.1 * n
        ref.close(f"box face {want_axis}", O.forces.f(sid), want, 1e-10, 1e-12)
        ref.close(f"box body {want_axis}", O.forces.f(bid), -want, 1e-10, 1e-12)

    # With the implicit squeeze of the pairs the walls stay explicit forces, among the "other
    # forces" of the implicit solve: a periodic scene with a Box under half the period runs,
    # and the box gets minus the sphere's wall force.
    from yade.wrapper import (Bo1_Box_Aabb, Bo1_Sphere_Aabb, ForceResetter, Ig2_Box_Sphere_ScGeom,
                              Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                              Ip2_FrictMat_FrictMat_FrictPhys,
                              Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)
    O.reset()
    O.periodic = True
    O.cell.setBox(12, 12, 12)
    s = utils.sphere((3, 3.1, 3), 1.0)
    s.state.vel = Vector3(0, -0.1, 0)
    sid = O.bodies.append(s)
    O.bodies.append(utils.sphere((8, 3.5, 3), 1.0))
    O.bodies.append(utils.sphere((8, 5.6, 3), 1.0))
    bid = O.bodies.append(utils.box((3, 1.5, 3), (2, 0.5, 2), fixed=True))
    runner = dy.engine(dy.Lubrication(log_term=False, squeeze="implicit"))
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                                 [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 runner, NewtonIntegrator(damping=0)]
    O.dt = 1e-2  # the limit at density 1000
    O.run(10, True)
    assert dy.engine_of(runner).last["Walls"]["pairs"] == 1
    f = O.forces.f(sid)
    assert f[1] > 0, f
    ref.close("implicit scene: box force", O.forces.f(bid), -np.array(f), 1e-14, 0)

    # The wall squeeze is explicit: O.dt above its limit is an error naming O.dt.
    s = utils.sphere((0, a + 0.1, 0), a)
    _, eng = step_once(O, [s, utils.wall(0.0, axis=1)], dy.Lubrication())
    O.dt = 1.0  # the limit is 0.144 at density 1000
    try:
        eng.step()  # the engine's Python side directly (a PyRunner would print the error)
    except ValueError as e:
        if "O.dt = 1 is invalid" not in str(e):
            raise AssertionError(f"error does not name O.dt: {e}") from e
        print("refused:", e)
    else:
        raise AssertionError("O.dt above the wall limit was accepted")
    print("walls: YADE Wall/Facet/Box lubrication == 6 pi eta a^2 v/h and the log shear")


ref.run(main)
