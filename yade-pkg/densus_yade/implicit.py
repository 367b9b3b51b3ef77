"""The implicit squeeze in a YADE step: densus' LubricationSplitting (backward Euler for the
squeeze, SPEC §4) solved on a mirror densus Scene of the YADE bodies, with the impulses
added to O.forces so that NewtonIntegrator(damping=0) then makes the implicit update.

What "the other forces" are: everything in O.forces when the densus engine runs (so it must
come after InteractionLoop and any other force engine) plus the densus engine's own
explicit forces (StokesDrag). The squeeze impulses are solved for the velocities
NewtonIntegrator will produce from them, so the update it makes beyond F/m is included:
  v += dt (F/m + gravity + prevVelGrad . v)      (periodic, O.cell.homoDeform > 1)
  v += (velGrad - prevVelGrad) . pos             (periodic, O.cell.homoDeform >= 1)
(NewtonIntegrator.prevVelGrad: the velocity gradient of its last step). Clumps (rods): the
mirror holds them as densus rigid bodies with YADE's mass and inertia, centre, velocity,
orientation and angular momentum (State.angMom, which YADE's aspherical integrator updates
by dt T) and YADE's member offsets, so a member's impulse moves its whole clump as in the
native solve.
"""
import numpy as np

from ._densus import densus, kernels
from .bridge import _maps, to_densus


def _qmul_rows(a, b):
    """Row-wise quaternion products (w, x, y, z)."""
    aw, ax, ay, az = a.T
    bw, bx, by, bz = b.T
    return np.stack([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw],
                    axis=1)


def _rotation(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _matrix(m):
    return np.array([[m[i, j] for j in range(3)] for i in range(3)], float)


def newton_of(O, where):
    """The NewtonIntegrator of O.engines, checked for what the implicit squeeze assumes."""
    from yade.wrapper import NewtonIntegrator
    found = [e for e in O.engines if isinstance(e, NewtonIntegrator)]
    if len(found) != 1:
        raise ValueError(f"{where}: O.engines has {len(found)} NewtonIntegrator(s): the implicit "
                         "squeeze is solved for the update of exactly one, after this engine")
    nw = found[0]
    if nw.damping != 0:
        raise ValueError(f"{where}: NewtonIntegrator.damping = {nw.damping} is invalid: must be "
                         "0 (the squeeze impulses are solved for the undamped update)")
    return nw


class ImplicitSqueeze:
    """The YADE side of the implicit squeeze for one Lubrication (forces.Lubrication with
    squeeze='implicit'); built on the first step (and again when O.bodies changes size)."""

    def __init__(self, lubrication, O):
        self.lub = lubrication
        self.O = O
        self.where = "densus_yade.Lubrication(squeeze='implicit')"
        self._n_bodies = -1
        self.sweeps = 0

    def _build(self, spheres):
        O, lp = self.O, self.lub.params
        if not O.periodic:
            raise ValueError(f"{self.where}: O.periodic is False is invalid: the mirror scene "
                             "of the solve is a densus periodic box (set O.periodic = True)")
        if lp["ambient_strain"] and self.lub.flow != "shear":
            raise ValueError(f"{self.where}: ambient_strain=True needs flow='shear' here (the "
                             "mirror scene's flow is the cell's simple shear)")
        self.newton = newton_of(O, self.where)
        scene = to_densus(O, contact=densus.HookeanContact(), drag=False)
        mp = _maps.pop(id(scene))[1]
        pairs = densus.PairForces(densus.Lubrication(**lp), None, self.lub.skin)
        split = densus.LubricationSplitting(pairs, scheme="implicit",
                                            tolerance=self.lub.tolerance,
                                            max_sweeps=self.lub.max_sweeps)
        scene.forces = [pairs]
        scene.integrator = densus.SplitIntegrator(split)
        self.scene, self.pairs, self.split = scene, pairs, split
        self.host = kernels.HostSqueeze(scene, pairs, split)
        row = {int(b): k for k, b in enumerate(spheres.ids)}
        self.ids = np.asarray(mp.sphere_ids, dtype=np.int64)
        self.perm = np.array([row[int(i)] for i in self.ids], dtype=np.int64)
        self.body = np.asarray(scene.particles.body, dtype=np.int64)
        self.free = self.body < 0
        self.member_ids = self.ids[~self.free]
        self.clump_ids = np.asarray(mp.clump_ids, dtype=np.int64)
        self.clump_states = [O.bodies[int(c)].state for c in self.clump_ids]
        blocked = [int(i) for i in list(self.ids[self.free]) + list(self.clump_ids)
                   if O.bodies[int(i)].state.blockedDOFs != ""]
        if blocked:
            raise ValueError(f"{self.where}: O.bodies[{blocked[0]}].state.blockedDOFs = "
                             f"{O.bodies[blocked[0]].state.blockedDOFs!r} is invalid: must be '' "
                             "(the squeeze solve moves every degree of freedom)")
        # The mirror's bodies are YADE's rigid bodies exactly: YADE's body frame (its
        # orientation), principal moments, and members' offsets from the clump's centre in
        # that frame (YADE's centre and principal axes come from its grid integration and
        # may sit slightly off the rod's geometric ones).
        mass = np.array([O.bodies[int(i)].state.mass for i in self.ids])
        bm = np.array([st.mass for st in self.clump_states], float)
        bi = np.array([[st.inertia[d] for d in range(3)] for st in self.clump_states],
                      float).reshape(-1, 3)
        if self.clump_states and not self.newton.exactAsphericalRot:
            raise ValueError(f"{self.where}: NewtonIntegrator.exactAsphericalRot = False is "
                             "invalid with clumps: must be True (the rods' update by angular "
                             "momentum)")
        x = spheres.x[self.perm]
        offset = np.zeros_like(x)
        for k, st in enumerate(self.clump_states):
            o = st.ori
            Q = _rotation([o[3], o[0], o[1], o[2]])
            m = self.body == k
            offset[m] = (x[m] - np.array([st.pos[d] for d in range(3)])) @ Q
        self.mass = mass
        self.member_mass = np.where(self.free, mass, 0.0)
        if len(bm):
            n_s = np.bincount(self.body[~self.free], minlength=len(bm))
            self.member_mass[~self.free] = (bm / n_s)[self.body[~self.free]]
        self.host.set_masses(np.where(self.free, 1.0 / mass, 1.0), bm, bi, offset)
        self.first = np.asarray(scene.bodies.first, dtype=np.int64)
        self._n_bodies = len(O.bodies)

    def _kicks(self, x, v, dt):
        """Velocity change NewtonIntegrator makes beyond dt F/m (see the module doc)."""
        O = self.O
        kick = np.zeros_like(v)
        g = np.array(list(self.newton.gravity), float)
        kick += dt * g
        if O.periodic and O.cell.homoDeform:
            P = _matrix(self.newton.prevVelGrad)
            L = _matrix(O.cell.nextVelGrad if O.cell.velGradChanged else O.cell.velGrad)
            if O.cell.homoDeform > 1:
                kick += dt * v @ P.T
            kick += x @ (L - P).T
        return kick

    def compute(self, spheres, cell, f_own, t_own, stress=False):
        """Densus' lubrication of this step (squeeze implicit) in the rows of `spheres`;
        f_own, t_own: the densus engine's other forces of the step, in the same rows."""
        O = self.O
        if len(O.bodies) != self._n_bodies:
            self._build(spheres)
        dt = O.dt
        perm, free = self.perm, self.free
        x, v = spheres.x[perm], spheres.v[perm]
        F = kernels.gather_by_id(O.forces.f, self.ids) + f_own[perm]
        # Torques move only rods in the solve (a free sphere's spin does not enter the normal
        # velocity): YADE's torques are read for clump members alone.
        T = t_own[perm]
        if self.member_ids.size:
            T[~free] += kernels.gather_by_id(O.forces.t, self.member_ids)
        kick = self._kicks(x, v, dt)
        F[free] += kick[free] * (self.mass[free, None] / dt)
        nb = len(self.clump_ids)
        if nb:
            st = self.clump_states
            bx = kernels.gather_attribute(st, "pos")
            bv = kernels.gather_attribute(st, "vel")
            bl = kernels.gather_attribute(st, "angMom")
            bq = kernels.gather_attribute(st, "ori")
            members = ~free
            F[members] += (self._kicks(bx, bv, dt)[self.body[members]]
                           * (self.member_mass[members, None] / dt))
            # Forces YADE engines put on a clump itself: on its first member, same torque.
            fc = kernels.gather_by_id(O.forces.f, self.clump_ids)
            tc = kernels.gather_by_id(O.forces.t, self.clump_ids)
            arm = x[self.first] - bx
            F[self.first] += fc
            T[self.first] += tc - np.cross(arm, fc)
        else:
            bx = bv = bl = np.zeros((0, 3))
            bq = np.zeros((0, 4))
        r = self.host.step(O.iter, O.time, dt, cell.le_offset, cell.le_velocity, x, v, F, T,
                           bx, bv, bl, bq, stress)
        self.sweeps = r["sweeps"]
        out = {"virial": r["virial"], "sweeps": r["sweeps"]}
        for key in ("force", "torque", "stress"):
            if key in r:
                a = np.zeros_like(r[key])
                a[perm] = r[key]
                out[key] = a
        return out
