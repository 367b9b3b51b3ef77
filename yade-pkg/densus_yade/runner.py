"""densus forces as an engine of a YADE scene: a PyRunner(iterPeriod=1) that gathers the
sphere states once, evaluates every densus force on them and adds the sum through O.forces.
A Lubrication(squeeze='implicit') is evaluated last, by implicit.ImplicitSqueeze: its squeeze
impulses need every other force of the step (YADE's O.forces and the engine's own).

Place it after InteractionLoop (which resets nothing: ForceResetter does) and before
NewtonIntegrator::

    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop(...),
                 densus_yade.engine(densus_yade.StokesDrag('shear'),
                                    densus_yade.Lubrication(log_term=False)),
                 NewtonIntegrator(damping=0)]
"""
import time

import numpy as np

from ._densus import kernels

from .forces import Lubrication
from .implicit import ImplicitSqueeze
from .walls import WallForces, YadePlanes
from .yade_io import YadeSpheres, cell_of, omega

_registry = {}


class DensusForces:
    """The Python side of the engine: its forces, the last results and timers."""

    def __init__(self, forces, O=None, gather="c", label="densus"):
        if not forces:
            raise ValueError("densus_yade.engine: give at least one force (StokesDrag, "
                             "Lubrication)")
        for f in forces:
            if not hasattr(f, "compute"):
                raise ValueError(f"densus_yade.engine: {f!r} is not a densus_yade force")
        self.forces = list(forces)
        self.O = O or omega()
        implicit = [f for f in self.forces
                    if isinstance(f, Lubrication) and f.squeeze == "implicit"]
        if len(implicit) > 1:
            raise ValueError("densus_yade.engine: at most one Lubrication(squeeze='implicit')")
        # The implicit squeeze comes last: it needs every other force of the step.
        self.explicit = [f for f in self.forces if not any(f is g for g in implicit)]
        self.implicit = ImplicitSqueeze(implicit[0], self.O) if implicit else None
        self.spheres = YadeSpheres(self.O, gather)
        self.planes = YadePlanes(self.O)
        self.walls = [(f, WallForces(f.params)) for f in self.forces
                      if isinstance(f, Lubrication) and f.walls]
        self._dt_checked = None
        self.label = label
        self.stress_every = 0  # > 0: per-sphere lubrication stress on steps iter % k == 0
        self.last = {}         # results of the last step, by force class name
        self.timers = {"gather": 0.0, "compute": 0.0, "scatter": 0.0}
        self.steps = 0

    def step(self):
        t0 = time.process_time()
        s = self.spheres.snapshot()
        cell = cell_of(self.O)
        t1 = time.process_time()
        F = np.zeros_like(s.x)
        T = np.zeros_like(s.x)
        want_stress = self.stress_every > 0 and self.O.iter % self.stress_every == 0
        for f in self.explicit:
            if isinstance(f, Lubrication):
                r = f.compute(s, cell, stress=want_stress)
            else:
                r = f.compute(s, cell)
            F += r["force"]
            T += r["torque"]
            self.last[type(f).__name__] = r
        if self.walls and self.planes:
            planes = self.planes.read()
            self._check_dt(s)
            for _, w in self.walls:
                r = w.compute(s, cell, planes)
                F += r["force"]
                T += r["torque"]
                self._add_to_bodies(r)
                self.last["Walls"] = r
        if self.implicit is not None:
            r = self.implicit.compute(s, cell, F, T, stress=want_stress)
            F += r["force"]
            T += r["torque"]
            self.last["Lubrication"] = r
        t2 = time.process_time()
        self.spheres.scatter(F, T)
        t3 = time.process_time()
        self.timers["gather"] += t1 - t0
        self.timers["compute"] += t2 - t1
        self.timers["scatter"] += t3 - t2
        self.steps += 1


    def _add_to_bodies(self, r):
        """The walls' share (minus the spheres') through O.forces, one row per wall body."""
        kernels.scatter(self.spheres._addF, r["body"], r["body_force"])
        kernels.scatter(self.spheres._addT, r["body"], r["body_torque"])

    def _check_dt(self, s):
        """The sphere-plane squeeze is explicit: O.dt must be below its limit (half the
        sphere-sphere explicit limit), whatever the squeeze of the pairs."""
        if self._dt_checked == (self.O.dt, len(s.radius)):
            return
        mass = np.array([self.O.bodies[int(i)].state.mass for i in s.ids])
        rho = mass / (4 / 3 * np.pi * s.radius ** 3)
        for f, _ in self.walls:
            p = f.params
            k = int(np.argmin(rho * s.radius ** 2))
            lim = kernels.wall_lubrication_time_step(float(s.radius[k]), float(rho[k]),
                                                     p["eta"], p["h_c"], p["h_out"],
                                                     p["log_term"])
            if self.O.dt > lim:
                raise ValueError(
                    f"O.dt = {self.O.dt:.6g} is invalid with YADE walls: the sphere-wall "
                    f"lubrication is explicit and needs O.dt <= {lim:.6g} (O.bodies"
                    f"[{int(s.ids[k])}], radius {s.radius[k]:g}, density {rho[k]:g}; "
                    "Lubrication(walls=False) leaves the walls dry)")
        self._dt_checked = (self.O.dt, len(s.radius))


def engine(*forces, label="densus", gather="c", O=None):
    """A YADE PyRunner that applies the given densus forces every step. Its Python object is
    ``densus_yade.engine_of(runner)`` (results of the last step, timers)."""
    import yade.wrapper as yw
    obj = DensusForces(forces, O, gather, label)
    key = len(_registry)
    _registry[key] = obj
    cmd = f"import densus_yade.runner as _dy; _dy._registry[{key}].step()"
    runner = yw.PyRunner(command=cmd, iterPeriod=1, initRun=True, label=label)
    obj.key = key
    return runner


def engine_of(runner):
    """The DensusForces object behind a PyRunner made by engine()."""
    cmd = runner.command
    for k, obj in _registry.items():
        if cmd.endswith(f"_registry[{k}].step()"):
            return obj
    raise ValueError(f"PyRunner(label={runner.label!r}) was not made by densus_yade.engine()")
