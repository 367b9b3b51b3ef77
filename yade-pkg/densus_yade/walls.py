"""YADE's plane bodies (Wall, Facet, Box) as the planes of densus' sphere-plane lubrication.

Each step the planes are read from the bodies' states (walls may move): a Wall is its plane
(both sides for sense 0, else the side it faces); a Facet is the plane of its triangle, for
spheres whose centre projects inside the triangle (either side); a Box is its six faces, each
for spheres outside the box whose centre projects inside the face. The plane's surface moves
with its body (state.vel, state.angVel about state.pos). Forces on the planes are summed per
body and added to it through O.forces, so that the wall body feels minus the spheres' force.

In a periodic cell each sphere meets a body at the minimum image of its offset from the
body's centre (no images of a body larger than half the cell: YADE's periodic collider
allows only those anyway, apart from allowBiggerThanPeriod).
"""
import numpy as np

from ._densus import kernels

_KINDS = ("Wall", "Facet", "Box")


def _rotation(q):
    """Rotation matrix of a YADE Quaternion."""
    m = q.toRotationMatrix()
    return np.array([[m[i, j] for j in range(3)] for i in range(3)])


def _vec(v):
    return np.array([v[0], v[1], v[2]], dtype=float)


class YadePlanes:
    """The plane surfaces of the Wall, Facet and Box bodies of a YADE scene, read each step.

    Arrays (P planes): point, normal (unit), velocity, spin, centre (the body's), body (id),
    side (+1: spheres with (x - point).normal >= 0 only; 0: either side), and for the bounded
    planes their extent: rectangles (box faces: in-plane axes t1, t2, half-sizes e1, e2 about
    `point`) and triangles (facets: vertices)."""

    def __init__(self, O):
        self.O = O
        self._n_bodies = -1
        self.bodies = []

    def _refresh(self):
        self.bodies = [b for b in self.O.bodies
                       if b is not None and b.shape is not None
                       and type(b.shape).__name__ in _KINDS]
        self._n_bodies = len(self.O.bodies)

    def __bool__(self):
        if len(self.O.bodies) != self._n_bodies:
            self._refresh()
        return bool(self.bodies)

    def read(self):
        """The planes of the current step (dict of arrays), or None without plane bodies."""
        if not self:
            return None
        rows = []
        for b in self.bodies:
            kind = type(b.shape).__name__
            st = b.state
            c, vel, spin = _vec(st.pos), _vec(st.vel), _vec(st.angVel)
            if kind == "Wall":
                axis, sense = int(b.shape.axis), int(b.shape.sense)
                n = np.zeros(3)
                n[axis] = 1.0 if sense >= 0 else -1.0
                rows.append((b.id, c, n, c, vel, spin, 0 if sense == 0 else 1, None, None))
            elif kind == "Facet":
                R = _rotation(st.ori)
                v = np.array([c + R @ _vec(p) for p in b.shape.vertices])
                n = np.cross(v[1] - v[0], v[2] - v[0])
                n /= np.linalg.norm(n)
                rows.append((b.id, v[0], n, c, vel, spin, 0, None, v))
            else:
                R = _rotation(st.ori)
                e = _vec(b.shape.extents)
                for d in range(3):
                    t1, t2 = (d + 1) % 3, (d + 2) % 3
                    for s in (1.0, -1.0):
                        n = s * R[:, d]
                        rect = (R[:, t1], R[:, t2], e[t1], e[t2])
                        rows.append((b.id, c + e[d] * n, n, c, vel, spin, 1, rect, None))
        return _pack(rows)


def _pack(rows):
    P = len(rows)
    out = {k: np.array([r[i] for r in rows], dtype=float).reshape(P, 3)
           for i, k in ((1, "point"), (2, "normal"), (3, "centre"), (4, "velocity"),
                        (5, "spin"))}
    out["body"] = np.array([r[0] for r in rows], dtype=np.int64)
    out["side"] = np.array([r[6] for r in rows], dtype=np.int64)
    out["rect"] = [r[7] for r in rows]
    out["tri"] = [r[8] for r in rows]
    return out


def _offsets(x, planes, cell):
    """Offsets (N, P, 3) of the spheres from each plane's body centre, minimum image in a
    periodic cell."""
    rel = x[:, None, :] - planes["centre"][None, :, :]
    if cell.periodic:
        if cell.shear_rate != 0 or cell.le_offset != 0:
            raise ValueError(f"densus_yade walls: {cell.source} is sheared (velGrad[0,1] = "
                             f"{cell.shear_rate}, hSize[0,1] = {cell.le_offset}): Wall, Facet "
                             "and Box bodies need an unsheared cell (move the walls instead)")
        for d in range(3):
            L = cell.edges[d]
            rel[..., d] -= L * np.round(rel[..., d] / L)
    return rel


def wall_pairs(x, radius, planes, cell, h_out):
    """(sphere, plane) pairs within h_out a of a plane, on its side and inside its extent, with
    the sphere's position as met by the plane (image nearest its body)."""
    rel = _offsets(x, planes, cell)
    n = planes["normal"]
    p_rel = planes["point"] - planes["centre"]                       # (P, 3)
    d = np.einsum("npk,pk->np", rel, n) - np.einsum("pk,pk->p", p_rel, n)[None, :]
    a = radius[:, None]
    ok = np.abs(d) - a <= h_out * a
    side = planes["side"][None, :] == 1
    ok &= ~side | (d >= 0)
    for k, rect in enumerate(planes["rect"]):
        if rect is None or not ok[:, k].any():
            continue
        t1, t2, e1, e2 = rect
        q = rel[:, k, :] - p_rel[k]
        ok[:, k] &= (np.abs(q @ t1) <= e1) & (np.abs(q @ t2) <= e2)
    for k, tri in enumerate(planes["tri"]):
        if tri is None or not ok[:, k].any():
            continue
        # the projection is inside when it is on the inner side of the three edges
        q = rel[:, k, :] + planes["centre"][k]
        inside = np.ones(len(q), dtype=bool)
        for j in range(3):
            A, B = tri[j], tri[(j + 1) % 3]
            inside &= np.cross(B - A, q - A) @ n[k] >= 0
        ok[:, k] &= inside
    i, k = np.nonzero(ok)
    return i, k, rel[i, k, :] + planes["centre"][k]


class WallForces:
    """Sphere-plane lubrication between the spheres and the plane bodies, for a Lubrication's
    parameters; compute() returns the forces on the spheres and per body on the walls."""

    def __init__(self, params):
        self.params = {k: params[k] for k in ("eta", "h_c", "h_out", "log_term")}

    def compute(self, spheres, cell, planes):
        n = len(spheres.radius)
        F, T = np.zeros((n, 3)), np.zeros((n, 3))
        ids = np.unique(planes["body"])
        Fb, Tb = np.zeros((len(ids), 3)), np.zeros((len(ids), 3))
        i, k, xm = wall_pairs(spheres.x, spheres.radius, planes, cell, self.params["h_out"])
        out = {"force": F, "torque": T, "body": ids, "body_force": Fb, "body_torque": Tb,
               "pairs": 0}
        if len(i) == 0:
            return out
        m = np.arange(len(i), dtype=np.int64)
        r = kernels.wall_lubrication(xm, spheres.v[i], spheres.w[i], spheres.radius[i],
                                     planes["point"], planes["normal"], planes["velocity"],
                                     planes["spin"], planes["centre"],
                                     np.stack([m, k], axis=1), **self.params)
        np.add.at(F, i, r["force"])
        np.add.at(T, i, r["torque"])
        row = np.searchsorted(ids, planes["body"])
        np.add.at(Fb, row, r["plane_force"])
        np.add.at(Tb, row, r["plane_torque"])
        out["pairs"] = r["pairs"]
        return out
