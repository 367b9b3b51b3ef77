"""Scene bridge: build a densus Scene from a YADE scene, run it in densus at full speed, and
write the state back into the YADE scene.

    scene = to_densus(O, lubrication=densus.Lubrication(log_term=False))
    scene.run(10000)
    from_densus(scene, O)      # positions, velocities, spins, orientations (and the cell)

Conversions at the boundary (YADE -> densus; the reverse on the way back):
- positions: YADE's are never wrapped; densus wraps them into [0, L) with Lees-Edwards images
  (the image above is shifted by O.cell.hSize[0,1] in x). Back in YADE each body takes the
  periodic image nearest to where it was, so bodies do not jump across the cell.
- velocities: YADE's streaming field is velGrad . r (zero at y = 0), densus' simple shear is
  zero at y = Ly/2: v_densus = v_yade(wrapped) - gammadot Ly/2.
- clumps of n_s equal collinear, equally spaced spheres -> densus rods (SPEC §3.4) with the
  clump's mass (densus takes its inertia from the exact union volume); orientation: the
  rod axis is densus' body e_x. Other clumps raise an error naming the clump.
- contact parameters: k_n from the materials (YADE's FrictPhys k_n = 2 E1 r1 E2 r2 /
  (E1 r1 + E2 r2), a single value when E r is the same for every sphere), k_t = k_n *
  poisson, mu_p = tan(frictionAngle). Give `contact=` to override.
- YADE's contact springs (shearForce) are not carried over: densus' tangential springs start
  from zero, and after from_densus YADE's interactions are cleared and found again.
Velocities on both sides are half-step (leapfrog) values, so they are copied unchanged.
"""
import math

import numpy as np

from ._densus import densus, kernels
from .yade_io import cell_of, omega

_maps = {}  # id(scene) -> _Map (kept with the scene it describes)


class _Map:
    def __init__(self):
        self.sphere_ids = []  # YADE id of each densus particle
        self.clump_ids = []   # YADE id of each densus body
        self.q_yade0 = []     # YADE clump orientation at to_densus (w, x, y, z)
        self.q_densus0 = []   # densus body orientation at to_densus
        self.shear_rate = 0.0
        self.offset0 = 0.0
        self.time0 = 0.0


def _wrap(p, v, cell):
    """Wraps YADE position p (with velocity v) into the densus box; returns both."""
    lx, ly, lz = cell.edges
    p, v = np.array(p, float), np.array(v, float)
    ky = math.floor(p[1] / ly)
    p[1] -= ky * ly
    p[0] -= ky * cell.le_offset
    v[0] -= ky * cell.le_velocity
    p[0] -= lx * math.floor(p[0] / lx)
    p[2] -= lz * math.floor(p[2] / lz)
    v[0] -= 0.5 * cell.le_velocity  # YADE's U = 0 at y = 0, densus' at y = Ly/2
    return p, v


def _nearest_image(p_new, v_new, p_old, cell):
    """YADE position/velocity of densus' wrapped p_new, at the image nearest p_old."""
    lx, ly, lz = cell.edges
    p, v = np.array(p_new, float), np.array(v_new, float)
    v[0] += 0.5 * cell.le_velocity
    d = p - np.asarray(p_old, float)
    ky = round(d[1] / ly)
    p[1] -= ky * ly
    p[0] -= ky * cell.le_offset
    v[0] -= ky * cell.le_velocity
    p[0] -= lx * round((p[0] - p_old[0]) / lx)
    p[2] -= lz * round((p[2] - p_old[2]) / lz)
    return p, v


def _quat_from_x(axis):
    """Unit quaternion (w, x, y, z) rotating e_x onto axis."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    c = a[0]
    if c < -1 + 1e-12:
        return [0.0, 0.0, 0.0, 1.0]
    axis_r = np.cross([1.0, 0.0, 0.0], a)
    w = math.sqrt(0.5 * (1 + c))
    s = 0.5 / w
    return [w, axis_r[0] * s, axis_r[1] * s, axis_r[2] * s]


def _qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return [aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw]


def _qconj(q):
    return [q[0], -q[1], -q[2], -q[3]]


def _rod_shape(O, clump):
    members = sorted(clump.shape.members.keys())
    bodies = [O.bodies[i] for i in members]
    radii = [b.shape.radius for b in bodies]
    where = f"clump O.bodies[{clump.id}]"
    if any(type(b.shape).__name__ != "Sphere" for b in bodies):
        raise ValueError(f"{where}: densus rods are made of spheres only")
    if max(radii) - min(radii) > 1e-12 * max(radii):
        raise ValueError(f"{where}: members have unequal radii {radii}: not a densus rod")
    x = np.array([list(b.state.pos) for b in bodies])
    if len(members) == 1:
        raise ValueError(f"{where}: a clump of one sphere: use a free sphere")
    axis = x[-1] - x[0]
    along = (x - x[0]) @ axis / np.dot(axis, axis)
    order = np.argsort(along)
    x = x[order]
    gaps = np.linalg.norm(np.diff(x, axis=0), axis=1)
    off = np.linalg.norm(np.cross(x - x[0], axis / np.linalg.norm(axis)), axis=1)
    if gaps.max() - gaps.min() > 1e-9 * gaps.max() or off.max() > 1e-9 * gaps.max():
        raise ValueError(f"{where}: members are not equally spaced on a line: not a densus rod")
    shape = densus.RodShape(n_s=len(members), spacing=float(gaps.mean()), radius=radii[0])
    return shape, [members[k] for k in order], x


def _contact_from_materials(O, radii_by_id):
    kr, kt_ratio, mu = set(), set(), set()
    for i, a in radii_by_id.items():
        m = O.bodies[i].material
        kr.add(round(m.young * a, 9))
        kt_ratio.add(round(m.poisson, 12))
        mu.add(round(math.tan(m.frictionAngle), 12))
    if len(kr) != 1 or len(kt_ratio) != 1 or len(mu) != 1:
        raise ValueError("to_densus: the materials give different k_n (young*radius), k_t/k_n "
                         "(poisson) or mu_p (tan frictionAngle) for different spheres; densus "
                         "has one contact law: pass contact=densus.HookeanContact(...)")
    k = kr.pop()
    return densus.HookeanContact(k_n=k, k_t=k * kt_ratio.pop(), mu_p=mu.pop())


def to_densus(O=None, flow=None, eta=1.0, lubrication=None, contact=None, drag=True):
    """A densus Scene of the YADE scene's spheres and clumps (rods), with engines
    [PairForces(lubrication, contact), StokesDrag (if drag), VelocityVerlet,
    RigidBodyIntegrator (if rods)]. flow: a densus.Flow; default simple shear from
    O.cell.velGrad. The time step is densus' own (scene.choose_time_step())."""
    O = O or omega()
    if not O.periodic:
        raise ValueError("to_densus: O.periodic is False: densus scenes are periodic boxes")
    cell = cell_of(O)
    lx, ly, lz = cell.edges
    if flow is None:
        flow = densus.SimpleShear(cell.shear_rate, ly)
    elif cell.shear_rate != 0 and not isinstance(flow, densus.SimpleShear):
        raise ValueError(f"to_densus: O.cell.velGrad[0,1] = {cell.shear_rate} but flow is "
                         f"{flow.name}: a sheared cell needs simple shear")
    spheres = [b for b in O.bodies if b is not None and type(b.shape).__name__ == "Sphere"]
    if not spheres:
        raise ValueError("to_densus: O.bodies has no spheres")
    radii = sorted({round(b.shape.radius, 12) for b in spheres})
    species = {r: k for k, r in enumerate(radii)}
    dens = [b.state.mass / (4 / 3 * math.pi * b.shape.radius ** 3)
            for b in spheres if not b.isClumpMember]
    rho_scene = float(np.median(dens)) if dens else 1.0
    scene = densus.Scene(densus.Box(lx, ly, lz), flow, eta, rho_scene)
    kernels.set_lees_edwards_offset(scene, cell.le_offset)
    mp = _Map()
    mp.shear_rate, mp.offset0, mp.time0 = cell.shear_rate, cell.le_offset, 0.0
    xs, vs, ws = [], [], []
    for b in O.bodies:
        if b is None:
            continue
        if b.isClump:
            shape, ids, _ = _rod_shape(O, b)
            rho = b.state.mass / shape.properties(1.0)["volume"]
            x, v = _wrap(b.state.pos, b.state.vel, cell)
            q = _quat_from_x(np.asarray(O.bodies[ids[-1]].state.pos)
                             - np.asarray(O.bodies[ids[0]].state.pos))
            first = len(scene.particles)
            scene.add_rod(list(x), q, shape, rho, list(v), list(b.state.angVel))
            mp.clump_ids.append(b.id)
            o = b.state.ori  # YADE Quaternion: (axis, angle) constructor; w, x, y, z fields
            mp.q_yade0.append([o[3], o[0], o[1], o[2]])
            mp.q_densus0.append(q)
            # densus places members along +e_x in order: match them to the sorted YADE ids,
            # by their minimum-image offsets from the centre (members are wrapped one by one).
            mx = scene.particles.x[first:first + shape.n_s] - scene.bodies.x[-1]
            ky = np.round(mx[:, 1] / ly)
            mx[:, 1] -= ky * ly
            mx[:, 0] -= ky * cell.le_offset
            mx[:, 0] -= lx * np.round(mx[:, 0] / lx)
            mx[:, 2] -= lz * np.round(mx[:, 2] / lz)
            order = np.argsort(mx @ np.asarray(scene.bodies.axis[-1]))
            mp.sphere_ids.extend(ids[k] for k in np.argsort(order))
            xs.append(None)
            continue
        if type(b.shape).__name__ != "Sphere" or b.isClumpMember:
            continue
        x, v = _wrap(b.state.pos, b.state.vel, cell)
        a = b.shape.radius
        rho = b.state.mass / (4 / 3 * math.pi * a ** 3)
        i = scene.particles.add(list(x), a, rho, species[round(a, 12)])
        mp.sphere_ids.append(b.id)
        xs.append((i, v, list(b.state.angVel)))
    v_all, w_all = scene.particles.v.copy(), scene.particles.w.copy()
    for item in xs:
        if item is not None:
            i, v, w = item
            v_all[i], w_all[i] = v, w
    scene.particles.v, scene.particles.w = v_all, w_all
    if contact is None:
        contact = _contact_from_materials(O, {b.id: b.shape.radius for b in spheres})
    forces = [densus.PairForces(lubrication, contact)]
    if drag:
        forces.append(densus.StokesDrag())
    scene.forces = forces
    scene.integrator = densus.SplitIntegrator()  # (the clumps' update when there are bodies)
    _maps[id(scene)] = (scene, mp)
    return scene


def _set_state(state, p, v, w):
    V = type(state.pos)  # YADE's Vector3
    state.pos, state.vel, state.angVel = V(*p), V(*v), V(*w)


def from_densus(scene, O=None, clear_interactions=True):
    """Writes the densus scene's positions, velocities, spins and clump orientations back to
    the YADE scene it came from (to_densus), and advances the cell's shear (hSize[0,1]) by
    the strain densus applied. YADE's interactions are cleared (contacts are found again by
    the collider on the next step)."""
    O = O or omega()
    if id(scene) not in _maps or _maps[id(scene)][0] is not scene:
        raise ValueError("from_densus: this densus scene was not made by to_densus")
    mp = _maps[id(scene)][1]
    cell = cell_of(O)
    if cell.shear_rate != mp.shear_rate:
        raise ValueError(f"from_densus: O.cell.velGrad[0,1] changed ({mp.shear_rate} -> "
                         f"{cell.shear_rate}) since to_densus")
    # The cell moves on by the shear densus applied.
    new_offset = mp.offset0 + mp.shear_rate * cell.edges[1] * (scene.time - mp.time0)
    h = O.cell.hSize
    h[0, 1] = new_offset
    O.cell.hSize = h
    cell = cell_of(O)
    P = scene.particles
    # By particle id: the densus scene may have sorted its particles in memory (sort_every).
    where = np.argsort(P.id)
    x, v, w = P.x[where], P.v[where], P.w[where]
    for i, bid in enumerate(mp.sphere_ids):
        st = O.bodies[bid].state
        p_new, v_new = _nearest_image(x[i], v[i], list(st.pos), cell)
        _set_state(st, p_new, v_new, w[i])
    if mp.clump_ids:
        B = scene.bodies
        bx, bv, bw, bq = B.x, B.v, B.w, B.orientation
        Q = type(O.bodies[mp.clump_ids[0]].state.ori)
        for k, cid in enumerate(mp.clump_ids):
            st = O.bodies[cid].state
            p_new, v_new = _nearest_image(bx[k], bv[k], list(st.pos), cell)
            _set_state(st, p_new, v_new, bw[k])
            rot = _qmul(list(bq[k]), _qconj(mp.q_densus0[k]))
            qw, qx, qy, qz = _qmul(rot, mp.q_yade0[k])
            st.ori = Q(qw, qx, qy, qz)
            mp.q_densus0[k], mp.q_yade0[k] = list(bq[k]), [qw, qx, qy, qz]
    mp.offset0, mp.time0 = new_offset, scene.time
    if clear_interactions:
        O.interactions.clear()
