"""H5MD output of a YADE run in the densus layout (docs/FILE_FORMAT.md), written by the densus
writer itself (densus.H5MDWriter) from a mirror densus Scene that is loaded with YADE's state
on output steps, so densus-analyze reads the file unchanged.

What goes in, per output step (the PyRunner runs after the densus engine, before Newton):
- positions wrapped into the box (Lees-Edwards, as densus), image counters;
- full-step velocities v + F dt / (2 m) (YADE's state.vel is a half-step value, as densus'),
  in densus' frame (U = 0 at y = Ly/2 for shear); clumps are written as densus rods
  (/particles/bodies: wrapped centres, image counters, orientations with the rod axis as body
  e_x, full-step V and W) and their members move rigidly with them (V + W x arm, spin W);
- stresses: contact part from YADE's interactions (F = normalForce + shearForce, the force on
  id2; branch r_12 = pos2 - pos1 + hSize . cellDist), lubrication part from the densus
  engine's pair sums; per-sphere S_i = -(1/2) sum_j r_ij (x) F_ij on snapshot steps;
- with `walls` (the YADE bodies of a bottom and a top wall): a run with walls' observables
  (docs/walls.md), the force on each wall's bodies in O.forces (YADE's contacts and the densus
  sphere-wall lubrication) over Lx Lz, and the total Stokes drag on the spheres.
"""
import math

import numpy as np

from ._densus import densus, kernels
from .bridge import _maps, to_densus
from .implicit import _qmul_rows, _rotation
from .yade_io import cell_of, omega

_outputs = {}


def _interaction_sums(O, index_of, n, per_sphere, H):
    """Contact virial sum r_12 (x) F_12, count, and per-sphere contact stress."""
    W = np.zeros((3, 3))
    S = np.zeros((n, 3, 3)) if per_sphere else None
    count = 0
    Hm = np.array([[H[i, j] for j in range(3)] for i in range(3)])
    for it in O.interactions:
        if not it.isReal:
            continue
        i1, i2 = index_of.get(it.id1), index_of.get(it.id2)
        if i1 is None or i2 is None:
            continue
        ph = it.phys
        F = np.array(ph.normalForce) + np.array(ph.shearForce)
        cd = it.cellDist
        r = (np.array(O.bodies[it.id2].state.pos) - np.array(O.bodies[it.id1].state.pos)
             + Hm @ np.array([cd[0], cd[1], cd[2]], float))
        w = np.outer(r, F)
        W += w
        count += 1
        if per_sphere:
            S[i1] -= 0.5 * w
            S[i2] -= 0.5 * w
    return W, count, S


class Clumps:
    """YADE clumps as the densus rods of the run file (/particles/bodies): a mirror scene
    with the rods (bridge.to_densus), loaded with the clumps' full-step states on output
    steps. Falsy when the scene has no clumps."""

    def __init__(self, O, spheres, flow, eta):
        self.O = O
        self.ids = [b.id for b in O.bodies if b is not None and b.isClump]
        if not self.ids:
            return
        self.scene = to_densus(O, flow=flow, eta=eta, contact=densus.HookeanContact(),
                               drag=False)
        mp = _maps.pop(id(self.scene))[1]
        row = {int(b): k for k, b in enumerate(spheres.ids)}
        self.perm = np.array([row[int(i)] for i in mp.sphere_ids], dtype=np.int64)
        self.states = [O.bodies[c].state for c in self.ids]
        self.members = [[row[int(m)] for m in O.bodies[c].shape.members.keys()]
                        for c in self.ids]
        conj = np.array(mp.q_yade0, float).reshape(-1, 4) * np.array([1, -1, -1, -1])
        self.r = _qmul_rows(conj, np.array(mp.q_densus0, float).reshape(-1, 4))
        self.ids_arr = np.asarray(self.ids, dtype=np.int64)

    def __bool__(self):
        return bool(self.ids)

    def _full_step(self):
        """Clump centres, orientations (YADE frame), full-step V and W: the half-step values
        plus half a kick of the step's loads (members' forces summed as NewtonIntegrator does)."""
        O, st = self.O, self.states
        X = kernels.gather_attribute(st, "pos")
        V = kernels.gather_attribute(st, "vel")
        Lm = kernels.gather_attribute(st, "angMom")
        q = kernels.gather_attribute(st, "ori")
        F = kernels.gather_by_id(O.forces.f, self.ids_arr)
        T = kernels.gather_by_id(O.forces.t, self.ids_arr)
        for k, mem in enumerate(self.members):
            ids = np.asarray([self._sid[m] for m in mem], dtype=np.int64)
            fm = kernels.gather_by_id(O.forces.f, ids)
            tm = kernels.gather_by_id(O.forces.t, ids)
            F[k] += fm.sum(axis=0)
            T[k] += tm.sum(axis=0) + np.cross(self._x[mem] - X[k], fm).sum(axis=0)
        half = 0.5 * O.dt
        W = np.zeros_like(V)
        for k, s in enumerate(st):
            R = _rotation(q[k])
            I = np.array([s.inertia[d] for d in range(3)])
            W[k] = R @ ((R.T @ (Lm[k] + half * T[k])) / I)
            V[k] += F[k] * (half / s.mass)
        return X, q, V, W

    def member_velocities(self, snapshot, v, w, cell):
        """Full-step member velocities V + W x (x_m - X) and spins W, in the rows of v (which
        carry the densus frame shift of each member already)."""
        self._x, self._sid = snapshot.x, snapshot.ids
        X, q, V, W = self._full_step()
        self._state = (X, q, V, W)
        v, w = v.copy(), w.copy()
        for k, mem in enumerate(self.members):
            u = V[k] + np.cross(W[k], snapshot.x[mem] - X[k])
            v[mem] += u - snapshot.v[mem]
            w[mem] = W[k]
        return v, w

    def load(self, cell):
        X, q, V, W = self._state
        lx, ly, lz = cell.edges
        # The rod's centre is the members' mean (YADE's clump centre comes from its grid
        # integration, a little off), so that members sit at centre + Q d_m in the file.
        c = np.array([self._x[mem].mean(axis=0) for mem in self.members])
        x, v = c, V + np.cross(W, c - X)
        image = np.zeros((len(x), 3), dtype=np.int32)
        ky = np.floor(x[:, 1] / ly)
        x[:, 1] -= ky * ly
        x[:, 0] -= ky * cell.le_offset
        v[:, 0] -= ky * cell.le_velocity + 0.5 * cell.le_velocity
        image[:, 1] = ky
        for d, L in ((0, lx), (2, lz)):
            k = np.floor(x[:, d] / L)
            x[:, d] -= k * L
            image[:, d] = k
        kernels.load_bodies(self.scene, x, image, _qmul_rows(q, self.r), v, W)


def _wall_ids(O, walls, spheres):
    """The YADE body ids of the bottom and the top wall, checked: existing bodies that are
    not among the spheres the densus engine acts on."""
    if walls is None:
        return None
    if len(walls) != 2 or not all(len(w) for w in walls):
        raise ValueError("H5MDOutput: walls must be (bottom ids, top ids), each a non-empty "
                         "list of YADE body ids")
    n = len(O.bodies)
    out = []
    for side, ids in zip(("bottom", "top"), walls):
        for i in ids:
            if not (0 <= int(i) < n) or O.bodies[int(i)] is None:
                raise ValueError(f"H5MDOutput: {side} wall body O.bodies[{i}] does not exist")
            if int(i) in spheres:
                raise ValueError(f"H5MDOutput: {side} wall body O.bodies[{i}] is one of the "
                                 "suspended spheres")
        out.append(np.asarray(ids, dtype=np.int64))
    return out


class H5MDOutput:
    """Writes the YADE scene every `observable_every` (rheology) and `snapshot_every`
    (particles) steps. `forces` is the DensusForces object of the densus engine
    (densus_yade.engine_of(runner)); flow: the densus flow of the run (for J and St).
    walls: (bottom ids, top ids), the YADE bodies of two walls, whose stresses (force / (Lx
    Lz)) and the spheres' total drag the file then records as a native run with walls does."""

    def __init__(self, filename, forces, flow, snapshot_every, observable_every,
                 parameters=None, O=None, eta=1.0, walls=None):
        self.O = O or omega()
        self.forces = forces
        forces.stress_every = snapshot_every
        self.snapshot_every, self.observable_every = snapshot_every, observable_every
        cell = cell_of(self.O)
        if not cell.periodic:
            raise ValueError("H5MDOutput: O.periodic is False: the densus layout is a periodic box")
        sp = forces.spheres
        sp.snapshot()  # builds the body list
        self.index_of = {int(b): k for k, b in enumerate(sp.ids)}
        self.walls = _wall_ids(self.O, walls, self.index_of)
        self.wall_samples = []  # (time, stress bottom, stress top, drag / area), as written
        radii = sorted({round(a, 12) for a in sp.radius})
        self.mass = np.array([self.O.bodies[int(i)].state.mass for i in sp.ids])
        for k, g in enumerate(sp.group):  # a clump member's mass is the clump's share
            if g >= 0:
                c = self.O.bodies[int(g)]
                self.mass[k] = c.state.mass / len(c.shape.members)
        lx, ly, lz = cell.edges
        self.clumps = Clumps(self.O, sp, flow, eta)
        if self.clumps:
            self.scene = self.clumps.scene  # rods: members in densus' order (to_densus)
        else:
            rho = float(np.median(self.mass / (4 / 3 * math.pi * sp.radius ** 3)))
            self.scene = densus.Scene(densus.Box(lx, ly, lz), flow, eta, rho)
            for a, m in zip(sp.radius, self.mass):
                self.scene.particles.add([0.5 * lx, 0.5 * ly, 0.5 * lz], float(a),
                                         float(m / (4 / 3 * math.pi * a ** 3)),
                                         radii.index(round(a, 12)))
        self.scene.dt = self.O.dt
        # The mirror scene never steps; its force list only names the physics in the file
        # (/parameters@engines; the writer needs a non-empty list).
        self.scene.forces = [densus.StokesDrag()]
        params = dict(parameters or {})
        params.setdefault("engine", "yade")
        self.writer = densus.H5MDWriter(self.scene, filename, snapshot_every, observable_every,
                                        params, profile_every=snapshot_every,
                                        host_walls=self.walls is not None)
        # the in-run profile sums of a native run, at the snapshots (densus.ProfileSampler)
        self.sampler = densus.ProfileSampler(self.writer)

    def __call__(self):
        O = self.O
        it = O.iter
        snap = it % self.snapshot_every == 0
        if it % self.observable_every != 0 and not snap:
            return
        cell = cell_of(O)
        sp = self.forces.spheres
        s = sp.snapshot()
        lx, ly, lz = cell.edges
        n = len(s.ids)
        # Wrap into the box (Lees-Edwards), velocities to densus' frame.
        x, v = s.x.copy(), s.v.copy()
        image = np.zeros((n, 3), dtype=np.int32)
        ky = np.floor(x[:, 1] / ly)
        x[:, 1] -= ky * ly
        x[:, 0] -= ky * cell.le_offset
        v[:, 0] -= ky * cell.le_velocity + 0.5 * cell.le_velocity
        image[:, 1] = ky
        for d, L in ((0, lx), (2, lz)):
            k = np.floor(x[:, d] / L)
            x[:, d] -= k * L
            image[:, d] = k
        # Full-step velocities of free spheres: v + F dt / (2 m).
        free = s.group < 0
        F = np.array([list(O.forces.f(int(i))) for i in s.ids])
        v[free] += F[free] * (0.5 * O.dt / self.mass[free, None])
        Wc, contacts, Sc = _interaction_sums(O, self.index_of, n, snap, O.cell.hSize)
        lub = self.forces.last.get("Lubrication")
        Wl = lub["virial"] if lub is not None else np.zeros((3, 3))
        Sl = lub.get("stress") if (lub is not None and snap) else None
        w = s.w
        if self.clumps:
            v, w = self.clumps.member_velocities(s, v, w, cell)
            x, v, w, image = (a[self.clumps.perm] for a in (x, v, w, image))
            Sc, Sl = (None if a is None else a[self.clumps.perm] for a in (Sc, Sl))
        kernels.load_state(self.scene, x, v, w, image, Sc, Sl, Wc, Wl, contacts, it, O.time,
                           cell.le_offset)
        if self.clumps:
            self.clumps.load(cell)
        kernels.apply(self.writer, self.scene)
        if snap:
            kernels.apply(self.sampler, self.scene)
        if self.walls is not None and it % self.observable_every == 0:
            self._append_walls(it, lx * lz)

    def _append_walls(self, it, area):
        """The walls' sample: O.forces on their bodies is complete here (contacts from
        InteractionLoop, sphere-wall lubrication from the densus engine, which runs before)."""
        O = self.O
        bottom, top = (kernels.gather_by_id(O.forces.f, ids).sum(axis=0) for ids in self.walls)
        drag = self.forces.last.get("StokesDrag")
        d = drag["force"].sum(axis=0) if drag is not None else np.zeros(3)
        self.writer.append_host_walls(it, O.time, bottom / area, top / area, d)
        self.wall_samples.append((O.time, bottom / area, top / area, d / area))

    def runner(self, label="densus_output"):
        """A PyRunner(iterPeriod=1) calling this output; place it after the densus engine
        and before NewtonIntegrator."""
        import yade.wrapper as yw
        key = len(_outputs)
        _outputs[key] = self
        a, b = self.snapshot_every, self.observable_every
        period = min(a, b) if max(a, b) % min(a, b) == 0 else 1
        return yw.PyRunner(command=f"import densus_yade.output as _o; _o._outputs[{key}]()",
                           iterPeriod=period, initRun=True, label=label)

    def flush(self):
        self.writer.flush()

    def close(self):
        """Closes the run file and marks it complete (a yade script ends with os._exit, which
        skips the destructors: close before reading the file or leaving)."""
        self.writer.close()
