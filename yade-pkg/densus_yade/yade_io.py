"""The boundary with YADE: reads sphere states and the cell from a YADE scene (Omega) into
plain arrays and adds forces back through O.forces. Everything YADE-specific is here.

YADE names -> densus names: b.shape.radius -> radius, b.state.pos/vel/angVel -> x/v/w,
b.clumpId (for clump members) -> group, O.cell.hSize[0,1] -> Lees-Edwards offset,
O.cell.velGrad[0,1] (or the pending O.cell.nextVelGrad) -> shear rate. Units are the scene's own; nothing is rescaled.
"""
import numpy as np

from ._densus import kernels
from .forces import Cell, Spheres


def omega():
    from yade.wrapper import Omega
    return Omega()


def cell_of(O):
    """Cell of a YADE scene. Periodic cells must be orthorhombic apart from simple shear in
    the x-y plane (the only shear the densus flows describe)."""
    if not O.periodic:
        return Cell(periodic=False, edges=(0.0, 0.0, 0.0), source="O.cell (O.periodic False)")
    h = O.cell.hSize
    # YADE stores an assignment to O.cell.velGrad in nextVelGrad (velGradChanged set);
    # NewtonIntegrator makes it the current velGrad at its next step (and zeroes
    # nextVelGrad). The intended flow is the pending one, so that step 0 and a scene not
    # stepped yet shear too.
    L = O.cell.nextVelGrad if O.cell.velGradChanged else O.cell.velGrad
    for (i, j) in [(1, 0), (2, 0), (0, 2), (1, 2), (2, 1)]:
        if h[i, j] != 0:
            raise ValueError(f"O.cell.hSize[{i},{j}] = {h[i, j]} is invalid: densus handles "
                             "only a cell sheared in x along y (hSize[0,1] may be non-zero)")
    for i in range(3):
        for j in range(3):
            if (i, j) != (0, 1) and L[i, j] != 0:
                raise ValueError(f"O.cell.velGrad[{i},{j}] = {L[i, j]} is invalid: densus "
                                 "handles only simple shear, velGrad[0,1] = dU_x/dy")
    return Cell(periodic=True, edges=(h[0, 0], h[1, 1], h[2, 2]), le_offset=h[0, 1],
                shear_rate=L[0, 1], source="O.cell")


class YadeSpheres:
    """The spheres of a YADE scene (free spheres and clump members), gathered as arrays.

    The list of bodies is cached and rebuilt when the number of bodies changes. gather='c'
    reads states through the densus C++ helper (Python C API), 'python' with a Python loop.
    """

    def __init__(self, O=None, gather="c"):
        if gather not in ("c", "python"):
            raise ValueError(f"gather = {gather!r} is invalid: must be 'c' or 'python'")
        self.O = O or omega()
        self.gather_mode = gather
        self._n_bodies = -1

    def _refresh(self):
        O = self.O
        ids, radius, group, states = [], [], [], []
        for b in O.bodies:
            if b is None or b.shape is None or type(b.shape).__name__ != "Sphere":
                continue
            ids.append(b.id)
            radius.append(b.shape.radius)
            group.append(b.clumpId if b.isClumpMember else -1)
            states.append(b.state)
        if not ids:
            raise ValueError("O.bodies has no spheres: the densus engines act on spheres "
                             "(free or clump members)")
        self.ids = np.asarray(ids, dtype=np.int64)
        self.radius = np.asarray(radius, dtype=float)
        self.group = np.asarray(group, dtype=np.int64)
        self.states = states
        self._n_bodies = len(O.bodies)
        f = O.forces
        self._addF, self._addT = f.addF, f.addT

    def snapshot(self):
        if len(self.O.bodies) != self._n_bodies:
            self._refresh()
        if self.gather_mode == "c":
            x, v, w = kernels.gather_states(self.states)
        else:
            n = len(self.states)
            x, v, w = np.empty((n, 3)), np.empty((n, 3)), np.empty((n, 3))
            for k, s in enumerate(self.states):
                p, u, o = s.pos, s.vel, s.angVel
                x[k] = p[0], p[1], p[2]
                v[k] = u[0], u[1], u[2]
                w[k] = o[0], o[1], o[2]
        return Spheres(self.ids, self.radius, self.group, x, v, w)

    def scatter(self, force, torque):
        """Adds force/torque rows to O.forces (clump members: YADE sums them into the clump)."""
        if self.gather_mode == "c":
            kernels.scatter(self._addF, self.ids, force)
            kernels.scatter(self._addT, self.ids, torque)
        else:
            # Tuples convert to YADE's Vector3 on the way in (cheaper than Vector3(*f)).
            addF, addT = self._addF, self._addT
            for i, f, t in zip(self.ids.tolist(), map(tuple, force.tolist()),
                               map(tuple, torque.tolist())):
                addF(i, f)
                addT(i, t)
