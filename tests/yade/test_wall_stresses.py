# yade -n -x: the wall observables H5MDOutput records for YADE wall bodies. Spheres between
# two moving Box tiles, in contact with them and with each other, with the densus drag and
# lubrication (log terms on) and YADE's contacts: at every sample the file's wall stresses
# times Lx Lz and its drag satisfy the suspension's momentum bookkeeping
# F_bottom + F_top = D - sum_spheres f (sphere-sphere forces cancel in pairs, so whatever the
# spheres get from the walls the walls get back), to rounding; the bodies named as walls must
# exist and not be suspended spheres.
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))
import reference as ref  # noqa: E402

L = (10.0, 14.0, 10.0)
V = 0.3


def scene(O):
    """Two tiles (each under half the period) at y = 2 and 12 moving at -V and +V; five
    spheres: one pressed into each tile, a touching pair in between, one free."""
    from yade import utils
    from yade.minieigenHP import Vector3
    from yade.wrapper import (Bo1_Box_Aabb, Bo1_Sphere_Aabb, ForceResetter, Ig2_Box_Sphere_ScGeom,
                              Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                              Ip2_FrictMat_FrictMat_FrictPhys,
                              Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

    import densus_yade as dy
    from densus_yade import suspension
    O.reset()
    O.periodic = True
    O.cell.setBox(*L)
    mats = suspension.materials(O, [1.0, 1.4], mu_p=0.3)
    walls = ([], [])
    for side, y, u in ((0, 2.0, -V), (1, 12.0, V)):
        t = utils.box((5.0, y, 5.0), (1.25, 0.5, 1.25), fixed=True, material=mats[1.0])
        t.state.vel = Vector3(u, 0, 0)
        walls[side].append(O.bodies.append(t))
    for c, a, v in (((4.6, 2.5 + 1.0 - 0.01, 5.2), 1.0, (0.1, -0.05, 0)),
                    ((5.5, 11.5 - 1.4 + 0.02, 4.4), 1.4, (-0.05, 0.02, 0.03)),
                    ((5.0, 6.0, 5.0), 1.4, (0.02, 0.0, 0.0)),
                    ((5.0 + 2.38, 6.1, 5.0), 1.0, (-0.04, 0.01, 0.0)),
                    ((1.5, 8.0, 8.0), 1.0, (0.0, 0.0, 0.05))):
        b = utils.sphere(c, a, material=mats[a])
        b.state.vel = Vector3(*v)
        O.bodies.append(b)
    flow = dy.densus.CouetteFlow(V, 2.5, 11.5)
    runner = dy.engine(dy.StokesDrag(flow), dy.Lubrication(log_term=True), O=O)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Box_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Box_Sphere_ScGeom()],
                                 [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 runner, NewtonIntegrator(damping=0)]
    O.dt = 5e-5
    return dy.engine_of(runner), flow, walls


def main():
    import h5py
    import numpy as np
    from yade.wrapper import Omega, PyRunner

    from densus_yade import output
    from densus_yade.output import H5MDOutput

    O = Omega()
    forces, flow, walls = scene(O)
    out_file = os.path.join(tempfile.mkdtemp(), "walls.h5")
    out = H5MDOutput(out_file, forces, flow, 4, 1, dict(walls="couette"), O=O, walls=walls)
    sphere_ids = np.asarray(forces.spheres.snapshot().ids, dtype=np.int64)
    seen = []

    def record():  # after the output: the step's forces are complete, Newton not yet run
        f = np.array([list(O.forces.f(int(i))) for i in sphere_ids])
        drag = forces.last["StokesDrag"]["force"].sum(axis=0)
        seen.append((O.iter, drag, f.sum(axis=0)))

    output._outputs["test_record"] = record
    O.engines = O.engines[:-1] + [out.runner(), PyRunner(
        command="import densus_yade.output as o; o._outputs['test_record']()", iterPeriod=1,
        initRun=True)] + O.engines[-1:]
    O.run(20, True)
    out.close()
    assert forces.last["Walls"]["pairs"] >= 2, forces.last["Walls"]["pairs"]
    assert len(O.interactions) >= 3  # both tiles and the pair in contact
    area = L[0] * L[2]
    with h5py.File(out_file, "r") as f:
        o = f["observables"]
        steps = o["wall_stress_bottom/step"][...]
        bottom, top = o["wall_stress_bottom/value"][...], o["wall_stress_top/value"][...]
        drag = o["drag_force/value"][...]
        np.testing.assert_array_equal(steps, o["stress/step"][...])
        np.testing.assert_array_equal(f["particles/all/wall"][...], 0)
    assert len(steps) == 20 and len(seen) == 20
    for k, (it, d, fsum) in enumerate(seen):
        assert steps[k] == it
        ref.close(f"drag, step {it}", drag[k], d, 1e-14, 1e-15)
        ref.close(f"walls = drag - spheres' force, step {it}", (bottom[k] + top[k]) * area,
                  d - fsum, 1e-9, 1e-12)
    # the tiles press back on the spheres pressed into them: normal stresses of both signs
    assert bottom[:, 1].mean() < 0 < top[:, 1].mean(), (bottom[:, 1], top[:, 1])

    # walls naming a body that is not there, or a suspended sphere
    for bad, says in ((([99], walls[1]), "bottom wall body O.bodies[99] does not exist"),
                      ((walls[0], [int(sphere_ids[0])]),
                       f"top wall body O.bodies[{int(sphere_ids[0])}] is one of the suspended")):
        try:
            H5MDOutput(out_file + ".bad", forces, flow, 4, 1, {}, O=O, walls=bad)
        except ValueError as e:
            if says not in str(e):
                raise AssertionError(f"error does not name the body: {e}") from e
            print("refused:", e)
        else:
            raise AssertionError(f"walls={bad} accepted")
    print("wall stresses: F_bottom + F_top = D - sum f of the spheres at every sample")


ref.run(main)
