"""The paper's suspension (Bhowmik & Ness 2025; SPEC §1-3) built as a YADE scene: YADE does the
contacts (Hookean normal spring + Coulomb-capped tangential spring,
Law2_ScGeom_FrictPhys_CundallStrack) and the integration (NewtonIntegrator, damping 0); the
densus engine adds the Stokes drag and the regularised lubrication, its squeeze implicit
(densus' LubricationSplitting, at native densus' contact-limited step) or explicit.

How the contact physics is set: Ip2_FrictMat_FrictMat_FrictPhys gives
k_n = 2 E1 r1 E2 r2 / (E1 r1 + E2 r2) and k_t = the same with E * poisson. One FrictMat per
radius with young = k_n / r and poisson = k_t / k_n makes E r = k_n for every sphere, so every
pair (1-1, 1-1.4, 1.4-1.4) gets exactly k_n and k_t (force per overlap); frictionAngle =
atan(mu_p). CundallStrack has no contact damping, as SPEC §3.3.
"""
import math

import numpy as np

from ._densus import densus
from .runner import engine, engine_of
from .forces import Lubrication, StokesDrag
from .bridge import _maps, to_densus
from .yade_io import omega

# densus' contact stiffness (k_n = k_t), so that the YADE scene is the densus one.
K_N = K_T = densus.CONTACT_STIFFNESS


def materials(O, radii, k_n=K_N, k_t=K_T, mu_p=0.2, rho=1.0):
    """One FrictMat per radius (see the module doc); returns {radius: material id}."""
    from yade.wrapper import FrictMat
    ids = {}
    for r in sorted(set(radii)):
        m = FrictMat(young=k_n / r, poisson=k_t / k_n, frictionAngle=math.atan(mu_p),
                     density=rho, label=f"densus_r{r:g}")
        ids[r] = O.materials.append(m)
    return ids


def add_spheres(O, x, radius, mats):
    from yade import utils
    ids = []
    for p, a in zip(x, radius):
        ids.append(O.bodies.append(utils.sphere([float(c) for c in p], float(a),
                                                material=mats[float(a)])))
    return ids


def add_rods(O, pack, mats, rho=1.0):
    """Rods of a densus rod packing as YADE clumps, with densus' exact union mass and
    principal inertia (YADE's grid integration of overlapping members is approximate)."""
    from yade import utils
    shape = pack.shape
    props = shape.properties(rho)
    n_s, s = shape.n_s, shape.spacing
    clumps = []
    for c, q in zip(pack.centre, np.asarray(pack.orientation)):
        w, qx, qy, qz = q  # rod axis = q e_x
        axis = np.array([1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + w * qz),
                         2 * (qx * qz - w * qy)])
        members = [utils.sphere([float(v) for v in np.asarray(c) + (m - 0.5 * (n_s - 1)) * s * axis],
                                shape.radius, material=mats[shape.radius]) for m in range(n_s)]
        cid = O.bodies.appendClumped(members, discretization=10)[0]
        st = O.bodies[cid].state
        st.mass = props["mass"]
        V = type(st.inertia)
        # YADE's clump frame is its principal frame; the rod's axial moment is the smallest.
        I = sorted([props["inertia_axial"], props["inertia_transverse"],
                    props["inertia_transverse"]])
        cur = sorted(range(3), key=lambda d: st.inertia[d])
        new = [0.0, 0.0, 0.0]
        for rank, d in enumerate(cur):
            new[d] = I[rank]
        st.inertia = V(*new)
        clumps.append(cid)
    add_spheres(O, pack.sphere_x, [pack.sphere_radius] * len(pack.sphere_x), mats)
    return clumps


def yade_engines(O, densus_runner, extra=()):
    """YADE's engine list for the suspension: contacts by YADE, then densus, then Newton."""
    from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, Ig2_Sphere_Sphere_ScGeom,
                              InsertionSortCollider, InteractionLoop,
                              Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                              NewtonIntegrator)
    return ([ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom_FrictPhys_CundallStrack()])]
            + ([densus_runner] if densus_runner is not None else []) + list(extra)
            + [NewtonIntegrator(damping=0, label="newton")])


# Time step of the explicit squeeze when none is given: below its lubrication limit at the
# plateau gap for the paper's model.
EXPLICIT_DT = 2e-4


def native_time_step(O, squeeze="implicit", log_term=False, eta=1.0):
    """The time step native densus picks (Scene.choose_time_step) for the scene in O with
    the squeeze integrated `squeeze`ly (implicit: contact-limited): (dt, limiting term)."""
    scene = to_densus(O, lubrication=densus.Lubrication(eta=eta, log_term=log_term), eta=eta)
    _maps.pop(id(scene), None)
    pairs = scene.forces[0]
    split = densus.LubricationSplitting(pairs) if squeeze == "implicit" else None
    scene.integrator = densus.SplitIntegrator(split)
    limits = scene.choose_time_step()
    return scene.dt, limits.limiting


def build(phi=0.55, n=500, mu_p=0.2, shear_rate=0.01, kappa=None, box=None, aspect=(1, 1, 1),
          seed=1, log_term=False, k_n=K_N, k_t=K_T, eta=1.0, rho=1.0, dt=None,
          rods=False, aspect_ratio=2.0, n_rods=None, hydro=True, gather="c", squeeze="implicit",
          O=None):
    """Builds the scene in O: periodic cell, spheres (or rods), materials, engines.

    shear_rate: homogeneous simple shear through O.cell.velGrad[0,1] (Lees-Edwards-like
    sheared cell); kappa: sinusoidal U_x = kappa sin(2 pi y/Ly) in a fixed cell instead.
    squeeze: 'implicit' (densus' backward-Euler squeeze; dt=None: the native densus step,
    contact-limited) or 'explicit' (dt=None: EXPLICIT_DT).
    Returns (runner, flow): the densus PyRunner (None if hydro=False) and the densus flow.
    """
    if squeeze not in ("implicit", "explicit"):
        raise ValueError(f"squeeze = {squeeze!r} is invalid: must be implicit or explicit")
    from yade.minieigenHP import Matrix3
    O = O or omega()
    O.reset()
    O.periodic = True
    if rods:
        pack = densus.rod_packing(phi=phi, n_rods=n_rods or n, box=box,
                                  aspect_ratio=aspect_ratio, seed=seed)
        edges = pack.box.edges
        O.cell.setBox(*edges)
        mats = materials(O, [pack.shape.radius, pack.sphere_radius], k_n, k_t, mu_p, rho)
        add_rods(O, pack, mats, rho)
    else:
        pack = (densus.random_packing(phi=phi, box=list(box), seed=seed) if box is not None
                else densus.random_packing(phi=phi, n=n, aspect=list(aspect), seed=seed))
        edges = pack.box.edges
        O.cell.setBox(*edges)
        mats = materials(O, list(pack.radius), k_n, k_t, mu_p, rho)
        add_spheres(O, pack.x, pack.radius, mats)
    ly = edges[1]
    if kappa is not None:
        flow = densus.Sinusoidal(kappa, ly)
        drag = StokesDrag("sinusoidal", kappa=kappa, eta=eta)
    else:
        flow = densus.SimpleShear(shear_rate, ly)
        drag = StokesDrag("shear", eta=eta)
        O.cell.velGrad = Matrix3(0, shear_rate, 0, 0, 0, 0, 0, 0, 0)
    runner = engine(drag, Lubrication(eta=eta, log_term=log_term, squeeze=squeeze),
                    gather=gather, O=O) if hydro else None
    O.engines = yade_engines(O, runner)
    if dt is None:
        dt = (native_time_step(O, squeeze, log_term, eta)[0] if squeeze == "implicit"
              else EXPLICIT_DT)
    O.dt = dt
    return runner, flow


def forces_of(runner):
    return engine_of(runner)
