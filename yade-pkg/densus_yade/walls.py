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


def _rotations(q):
    """Rotation matrices (B, 3, 3) of quaternions (B, 4) as w, x, y, z."""
    w, x, y, z = q.T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)],
                    axis=1)


def _vec(v):
    return np.array([v[0], v[1], v[2]], dtype=float)


def _faces(b):
    """The planes of one body in its own frame: rows of (point, normal, t1, t2, e1, e2, side,
    triangle or None); a Wall's frame is the lab's (YADE's Wall ignores its orientation)."""
    kind = type(b.shape).__name__
    inf = np.inf
    if kind == "Wall":
        n = np.zeros(3)
        n[int(b.shape.axis)] = 1.0 if int(b.shape.sense) >= 0 else -1.0
        t1, t2 = np.roll(n, 1), np.roll(n, 2)
        return [(np.zeros(3), n, t1, t2, inf, inf, 0 if int(b.shape.sense) == 0 else 1, None)], inf
    if kind == "Facet":
        v = np.array([_vec(p) for p in b.shape.vertices])
        n = np.cross(v[1] - v[0], v[2] - v[0])
        size = np.linalg.norm(n)
        if not size > 1e-12 * max(float(np.sum((v - v[0]) ** 2)), 1e-300):
            raise ValueError(f"densus_yade walls: O.bodies[{b.id}] is a Facet without a plane "
                             f"(vertices {v.tolist()} are collinear): give it three vertices "
                             "spanning a triangle, or leave it out of the scene")
        n /= size
        t1 = (v[1] - v[0]) / np.linalg.norm(v[1] - v[0])
        return ([(v[0], n, t1, np.cross(n, t1), inf, inf, 0, v)],
                float(np.max(np.linalg.norm(v, axis=1))))
    e = _vec(b.shape.extents)
    rows = []
    for d in range(3):
        i1, i2 = (d + 1) % 3, (d + 2) % 3
        for sgn in (1.0, -1.0):
            n = np.zeros(3)
            n[d] = sgn
            rows.append((e[d] * n, n, np.eye(3)[i1], np.eye(3)[i2], e[i1], e[i2], 1, None))
    return rows, float(np.linalg.norm(e))


class YadePlanes:
    """The plane surfaces of the Wall, Facet and Box bodies of a YADE scene, read each step.

    The faces' shapes in their bodies' frames are kept (rebuilt when the number of bodies
    changes); each step the bodies' pos, ori, vel and angVel place them. read() gives, for P
    planes: point, normal (unit), in-plane axes t1, t2 with half-sizes e1, e2 about point
    (box faces; inf: unbounded), triangle vertices (facets), side (+1: spheres with
    (x - point).normal >= 0 only; 0: either), the body's velocity, spin, centre, reach (a
    bounding radius) and id."""

    def __init__(self, O):
        self.O = O
        self._n_bodies = -1
        self.bodies = []

    def _refresh(self):
        self.bodies = [b for b in self.O.bodies
                       if b is not None and b.shape is not None
                       and type(b.shape).__name__ in _KINDS]
        self._n_bodies = len(self.O.bodies)
        if not self.bodies:
            return
        rows, owner, reach, tri = [], [], [], []
        for k, b in enumerate(self.bodies):
            faces, r = _faces(b)
            reach.append(r)
            for f in faces:
                rows.append(f)
                owner.append(k)
        self.states = [b.state for b in self.bodies]
        self.ids = np.array([b.id for b in self.bodies], dtype=np.int64)
        self.rotates = np.array([type(b.shape).__name__ != "Wall" for b in self.bodies])
        self.reach = np.array(reach)
        self.owner = np.array(owner, dtype=np.int64)
        self.local = {k: np.array([r[i] for r in rows], dtype=float)
                      for i, k in ((0, "point"), (1, "normal"), (2, "t1"), (3, "t2"),
                                   (4, "e1"), (5, "e2"))}
        self.side = np.array([r[6] for r in rows], dtype=np.int64)
        self.tri_faces = np.array([k for k, r in enumerate(rows) if r[7] is not None],
                                  dtype=np.int64)
        self.tri_local = np.array([rows[k][7] for k in self.tri_faces]).reshape(-1, 3, 3)

    def __bool__(self):
        if len(self.O.bodies) != self._n_bodies:
            self._refresh()
        return bool(self.bodies)

    def read(self):
        """The planes of the current step (dict of arrays), or None without plane bodies."""
        if not self:
            return None
        X, V, W = kernels.gather_states(self.states)
        R = _rotations(kernels.gather_attribute(self.states, "ori"))
        R[~self.rotates] = np.eye(3)
        Rf = R[self.owner]
        lab = {k: np.einsum("pij,pj->pi", Rf, self.local[k]) for k in ("point", "normal",
                                                                        "t1", "t2")}
        o = self.owner
        tri = (X[o[self.tri_faces], None, :]
               + np.einsum("pij,pvj->pvi", Rf[self.tri_faces], self.tri_local))
        return dict(point=X[o] + lab["point"], normal=lab["normal"], t1=lab["t1"], t2=lab["t2"],
                    e1=self.local["e1"], e2=self.local["e2"], side=self.side,
                    tri_faces=self.tri_faces, tri=tri, velocity=V[o], spin=W[o], centre=X[o],
                    owner=o, body_centre=X, body_reach=self.reach, body=self.ids)


def _min_image(rel, cell):
    if cell.periodic:
        if cell.shear_rate != 0 or cell.le_offset != 0:
            raise ValueError(f"densus_yade walls: {cell.source} is sheared (velGrad[0,1] = "
                             f"{cell.shear_rate}, hSize[0,1] = {cell.le_offset}): Wall, Facet "
                             "and Box bodies need an unsheared cell (move the walls instead)")
        L = np.asarray(cell.edges, dtype=float)
        rel -= L * np.round(rel / L)
    return rel


def wall_pairs(x, radius, planes, cell, h_out):
    """(sphere, plane) pairs within h_out a of a plane, on its side and inside its extent, with
    the sphere's position as met by the plane (the image nearest its body)."""
    # (sphere, body) candidates: within the body's bounding radius plus the reach
    a_max = float(radius.max())
    rel_b = _min_image(x[:, None, :] - planes["body_centre"][None, :, :], cell)
    near = np.linalg.norm(rel_b, axis=2) <= planes["body_reach"][None, :] + (1 + h_out) * a_max
    i_b, b = np.nonzero(near)
    # expand to the bodies' faces
    faces = [np.nonzero(planes["owner"] == k)[0] for k in range(len(planes["body"]))]
    counts = np.array([len(faces[k]) for k in b], dtype=np.int64)
    i = np.repeat(i_b, counts)
    k = np.concatenate([faces[q] for q in b]) if len(b) else np.zeros(0, dtype=np.int64)
    rel = np.repeat(rel_b[i_b, b], counts, axis=0)  # sphere - body centre
    q = rel - (planes["point"][k] - planes["centre"][k])  # sphere - plane point
    d = np.einsum("mk,mk->m", q, planes["normal"][k])
    a = radius[i]
    ok = (np.abs(d) - a <= h_out * a) & ((planes["side"][k] == 0) | (d >= 0))
    ok &= np.abs(np.einsum("mk,mk->m", q, planes["t1"][k])) <= planes["e1"][k]
    ok &= np.abs(np.einsum("mk,mk->m", q, planes["t2"][k])) <= planes["e2"][k]
    if len(planes["tri_faces"]):
        slot = -np.ones(len(planes["normal"]), dtype=np.int64)
        slot[planes["tri_faces"]] = np.arange(len(planes["tri_faces"]))
        m = np.nonzero(ok & (slot[k] >= 0))[0]
        if len(m):
            # inside when on the inner side of the three edges
            T = planes["tri"][slot[k[m]]]
            p = rel[m] + planes["centre"][k[m]]
            n = planes["normal"][k[m]]
            inside = np.ones(len(m), dtype=bool)
            for j in range(3):
                A, B = T[:, j], T[:, (j + 1) % 3]
                inside &= np.einsum("mk,mk->m", np.cross(B - A, p - A), n) >= 0
            ok[m] = inside
    return i[ok], k[ok], rel[ok] + planes["centre"][k[ok]]


class WallForces:
    """Sphere-plane lubrication between the spheres and the plane bodies, for a Lubrication's
    parameters; compute() returns the forces on the spheres and per body on the walls."""

    def __init__(self, params):
        self.params = {k: params[k] for k in ("eta", "h_c", "h_out", "log_term")}

    def compute(self, spheres, cell, planes):
        n = len(spheres.radius)
        F, T = np.zeros((n, 3)), np.zeros((n, 3))
        ids = planes["body"]
        Fb, Tb = np.zeros((len(ids), 3)), np.zeros((len(ids), 3))
        i, k, xm = wall_pairs(spheres.x, spheres.radius, planes, cell, self.params["h_out"])
        out = {"force": F, "torque": T, "body": ids, "body_force": Fb, "body_torque": Tb,
               "pairs": 0}
        if len(i) == 0:
            return out
        m = np.arange(len(i), dtype=np.int64)
        # one plane row per pair, so that each plane's force is the pair's
        r = kernels.wall_lubrication(xm, spheres.v[i], spheres.w[i], spheres.radius[i],
                                     planes["point"][k], planes["normal"][k],
                                     planes["velocity"][k], planes["spin"][k],
                                     planes["centre"][k], np.stack([m, m], axis=1),
                                     **self.params)
        np.add.at(F, i, r["force"])
        np.add.at(T, i, r["torque"])
        np.add.at(Fb, planes["owner"][k], r["plane_force"])
        np.add.at(Tb, planes["owner"][k], r["plane_torque"])
        out["pairs"] = r["pairs"]
        return out
