"""Wall-bounded scenes (docs/walls.md): plane Couette and pressure-driven channel flow between
rough walls made of frozen particles, in a box periodic in x, y and z whose wall layer around
y = 0 separates the gap from its periodic image.

Spheres: one random packing fills the whole box; the spheres whose centres lie within
wall_thickness of y = 0 (either side) become the walls, so the walls are the suspension's own
bidisperse spheres, frozen at its volume fraction, and the gap starts homogeneous.
Rods: the wall layer is a sphere packing at WALL_PHI and the rods are packed in the gap,
kept ROD_MARGIN + their half length away from the layer (no overlaps at the start; the
depleted layer fills within the first strain units).
"""
import math

from . import _densus as core
from . import parameters as table
from .scenes import (DEFAULT_INTEGRATOR, DEFAULT_SORT_EVERY, H_C, H_OUT, K_N, K_T, SKIN,
                     _check, _max_rate, _number, _suspension)

WALL_FLOWS = ("couette", "channel", "tabulated")
DEFAULT_WALL_THICKNESS = table.default("wall_thickness")
# Volume fraction of the sphere layer of a rod scene's walls: dense enough that no rod member
# passes through a frozen layer two large radii thick (random close packing is ~0.64).
WALL_PHI = 0.58
# Clearance between the rods' packing box and the wall layer: a large wall sphere plus a rod
# sphere, so that no rod member overlaps a wall particle at the start.
ROD_MARGIN = core.RADIUS_SMALL * (1.0 + core.SIZE_RATIO)


def _wall_box(box, gap, wall_thickness):
    """(Lx, Ly, Lz, gap) of the wall-bounded box: Ly = gap + 2 wall_thickness."""
    _check("box", box, isinstance(box, (list, tuple)) and len(box) == 3, "[Lx, Ly, Lz]")
    table.check("wall_thickness", wall_thickness)
    lx, ly, lz = (float(e) for e in box)
    if gap is None:
        gap = ly - 2 * wall_thickness
        _check("box Ly", ly, gap > 0, f"> 2 wall_thickness = {2 * wall_thickness:g} (the gap "
               "is Ly - 2 wall_thickness)")
    table.check("gap", gap)
    return lx, gap + 2 * wall_thickness, lz, float(gap)


def _rod_packings(phi, lx, ly, lz, gap, wall_thickness, seed, aspect_ratio):
    """The rods in the gap (a RodPacking in the whole box) and the sphere layer's packing."""
    shape = core.RodShape(aspect_ratio=aspect_ratio)
    half = 0.5 * (shape.n_s - 1) * shape.spacing
    margin = ROD_MARGIN + half
    inner = gap - 2 * margin
    _check("gap", gap, inner > 2 * margin, f"> {4 * margin:.3g} for rods of aspect ratio "
           f"{aspect_ratio:g} (their packing box keeps {margin:.3g} from each wall)")
    rods = core.rod_packing(phi=phi, box=[lx, inner, lz], aspect_ratio=aspect_ratio, seed=seed)
    rods = core.moved_rod_packing(rods, wall_thickness + margin, core.Box(lx, ly, lz))
    layer = core.random_packing(phi=WALL_PHI, box=[lx, 2 * wall_thickness, lz], seed=seed + 1)
    return rods, layer


def _add_layer(layer, wall_thickness, ly):
    """Adds the layer's spheres centred on y = 0 (wrapped into the box)."""
    def add(scene):
        for x, a, s in zip(layer.x, layer.radius, layer.species):
            y = x[1] - wall_thickness
            scene.particles.add([x[0], y + ly if y < 0 else y, x[2]], a, 1.0, s)
    return add


def wall_scene(walls, phi, mu_p, box, gap=None, wall_thickness=DEFAULT_WALL_THICKNESS,
               wall_speed=None, u_max=None, profile=None, seed=1, log_term=True, k_n=K_N,
               k_t=K_T, h_c=H_C, h_out=H_OUT, skin=SKIN, dt=None, rods=False, aspect_ratio=2.0,
               integrator=DEFAULT_INTEGRATOR, ambient_strain=False,
               sort_every=DEFAULT_SORT_EVERY):
    """Spheres (or rods) between two rough walls: walls = "couette" (walls at -wall_speed and
    +wall_speed, linear streaming flow), "channel" (walls at rest, drag toward the plane
    Poiseuille profile of centre-line speed u_max) or "tabulated" (drag toward `profile`: U_x
    samples at y_k = y_bottom + k gap / (n - 1), the ends being the walls' velocities).
    box = [Lx, Ly, Lz]; gap (optional) sets Ly = gap + 2 wall_thickness. Returns (scene, pairs, parameters) as shear_scene does."""
    _check("walls", walls, walls in WALL_FLOWS, "one of " + ", ".join(WALL_FLOWS))
    _number("phi", phi)
    lx, ly, lz, gap = _wall_box(box, gap, wall_thickness)
    y_bottom, y_top = wall_thickness, ly - wall_thickness
    if walls == "couette":
        wall_speed = table.default("wall_speed") if wall_speed is None else wall_speed
        table.check("wall_speed", wall_speed)
        flow = core.CouetteFlow(wall_speed, y_bottom, y_top)
    elif walls == "channel":
        u_max = table.default("u_max") if u_max is None else u_max
        table.check("u_max", u_max)
        flow = core.ChannelFlow(u_max, y_bottom, y_top)
    else:
        _check("profile", profile, profile is not None, "given for walls = 'tabulated' (U_x "
               "samples across the gap)")
        flow = core.TabulatedWallFlow(list(profile), y_bottom, y_top)
    names = {"couette": ("wall_speed", wall_speed), "channel": ("u_max", u_max),
             "tabulated": ("profile", "table")}
    _max_rate(*names[walls], flow.max_shear_rate)
    if walls != "tabulated" and profile is not None:
        raise ValueError(f"profile is for walls = 'tabulated', not {walls!r}")
    add_first = None
    if rods:
        packing, layer = _rod_packings(phi, lx, ly, lz, gap, wall_thickness, seed, aspect_ratio)
        add_first = _add_layer(layer, wall_thickness, ly)
    else:
        packing = core.random_packing(phi=phi, box=[lx, ly, lz], seed=seed)
    scene, pairs, parameters = _suspension(packing, flow, mu_p, log_term, k_n, k_t, h_c, h_out,
                                           skin, dt, integrator, ambient_strain, sort_every,
                                           add_first=add_first)
    counts = core.freeze_walls(scene)
    p = scene.particles
    free = p.wall == 0
    solid = sum(4.0 / 3.0 * math.pi * a ** 3 for a, f in zip(p.radius, free) if f)
    if rods:  # members overlap: the rods' union volumes
        solid = sum(scene.bodies.volume)
    parameters.update(Ly=ly, shear_rate=0.0, kappa=0.0, phi_target=float(phi), seed=int(seed),
                      walls=walls, gap=gap, wall_thickness=float(wall_thickness),
                      wall_speed=float(wall_speed or 0.0), u_max=float(u_max or 0.0),
                      y_bottom=y_bottom, y_top=y_top, n_wall_bottom=int(counts.bottom),
                      n_wall_top=int(counts.top), phi_gap=solid / (lx * gap * lz))
    return scene, pairs, table.record(parameters)


def couette_scene(phi, mu_p, box, wall_speed=None, **options):
    """Plane Couette flow between rough walls at -wall_speed and +wall_speed (wall_scene)."""
    return wall_scene("couette", phi, mu_p, box, wall_speed=wall_speed, **options)


def channel_scene(phi, mu_p, box, u_max=None, **options):
    """Pressure-driven channel flow between rough walls at rest (wall_scene)."""
    return wall_scene("channel", phi, mu_p, box, u_max=u_max, **options)
