"""Hydrodynamic forces of densus (SPEC §3.1-3.2) on plain arrays: nothing here depends on YADE.

Each force object has ``compute(spheres, cell)`` returning per-sphere forces and torques (and,
for pair forces, the virial). The arithmetic is done by the densus C++ kernels
(``densus.kernels``); this module only converts frames and validates options.

Frames. YADE's streaming field in a periodic cell is ``U = velGrad . r`` (zero at y = 0);
densus' simple shear is ``U_x = gammadot (y - Ly/2)``. Forces depend only on velocities
relative to U, so the drag is evaluated with y shifted by +Ly/2, which gives YADE's field
exactly without wrapping positions.
"""
from dataclasses import dataclass

import numpy as np

from ._densus import densus, kernels


@dataclass
class Spheres:
    """Snapshot of the spheres a force acts on (any units, consistent with eta)."""
    ids: np.ndarray     # (N,) body ids in the host code (YADE: b.id)
    radius: np.ndarray  # (N,)
    group: np.ndarray   # (N,) rigid body (clump) id, -1 for a free sphere: never paired within
    x: np.ndarray       # (N, 3) positions (unwrapped allowed)
    v: np.ndarray       # (N, 3) lab-frame velocities
    w: np.ndarray       # (N, 3) angular velocities


@dataclass
class Cell:
    """Periodic cell: orthorhombic edges plus a Lees-Edwards shift of the images above in y
    (YADE: the second column of O.cell.hSize is (le_offset, Ly, 0))."""
    periodic: bool
    edges: tuple                  # (Lx, Ly, Lz)
    le_offset: float = 0.0        # x shift of the image above (unwrapped: total shear * Ly)
    shear_rate: float = 0.0       # dU_x/dy of the cell (YADE: O.cell.velGrad[0, 1])
    source: str = "cell"          # how to name the cell in error messages

    @property
    def le_velocity(self):
        return self.shear_rate * self.edges[1]


def _flow_name(flow):
    return flow if isinstance(flow, str) else type(flow).__name__


class StokesDrag:
    """Stokes drag F = 6 pi eta a (U - u) and torque T = 8 pi eta a^3 (Omega - w), SPEC §3.1.

    flow: 'shear' (U = gammadot y x^, gammadot taken from the cell's velocity gradient each
    step), 'sinusoidal' (U_x = kappa sin(2 pi y / Ly), fixed cell), 'tabulated' (periodic
    profile: `samples` at y_k = k Ly / n, periodic cubic spline) or any densus.Flow.
    eta: fluid viscosity in the host's units (YADE's LinearDragEngine calls it nu).
    """

    def __init__(self, flow="shear", kappa=None, samples=None, eta=1.0):
        if not (np.isfinite(eta) and eta > 0):
            raise ValueError(f"StokesDrag: eta = {eta} is invalid: must be finite and > 0")
        if flow not in ("shear", "sinusoidal", "tabulated") and not isinstance(flow, densus.Flow):
            raise ValueError(f"StokesDrag: flow = {flow!r} is invalid: must be 'shear', "
                             "'sinusoidal', 'tabulated' or a densus.Flow")
        if flow == "sinusoidal" and (kappa is None or not np.isfinite(kappa)):
            raise ValueError("StokesDrag: flow='sinusoidal' needs kappa (finite amplitude)")
        if flow == "tabulated" and (samples is None or len(samples) < 4):
            raise ValueError("StokesDrag: flow='tabulated' needs samples (>= 4 values of U_x)")
        self.flow, self.kappa, self.eta = flow, kappa, float(eta)
        self.samples = None if samples is None else [float(s) for s in samples]
        self._cache = (None, None)

    def densus_flow(self, cell):
        """The densus flow for this cell, and the y shift that maps the host frame onto it."""
        ly = cell.edges[1]
        if isinstance(self.flow, densus.Flow):
            return self.flow, 0.0
        if self.flow == "shear":
            if not cell.periodic:
                raise ValueError(f"StokesDrag(flow='shear'): {cell.source} is not periodic: "
                                 "simple shear is taken from a periodic cell's velGrad")
            key = ("shear", cell.shear_rate, ly)
            if self._cache[0] != key:
                self._cache = (key, densus.SimpleShear(cell.shear_rate, ly))
            return self._cache[1], 0.5 * ly
        if cell.shear_rate != 0:
            raise ValueError(f"StokesDrag(flow={self.flow!r}): {cell.source} is sheared "
                             f"(velGrad[0,1] = {cell.shear_rate}): this flow needs a fixed cell")
        key = (self.flow, ly)
        if self._cache[0] != key:
            f = (densus.Sinusoidal(self.kappa, ly) if self.flow == "sinusoidal"
                 else densus.TabulatedFlow(self.samples, ly))
            self._cache = (key, f)
        return self._cache[1], 0.0

    def compute(self, spheres, cell):
        flow, shift = self.densus_flow(cell)
        x = spheres.x
        if shift:
            x = x.copy()
            x[:, 1] += shift
        f, t = kernels.stokes_drag(flow, x, spheres.v, spheres.w, spheres.radius, self.eta)
        return {"force": f, "torque": t}


class Lubrication:
    """Regularised lubrication of SPEC §3.2 on every pair with gap h < h_out a'.

    Squeeze 6 pi eta (a_i a_j/(a_i+a_j))^2 / max(h, h_c a') v_n; log shear term (log_term)
    with its torques; active in contact (h < 0 uses h_c). h_c and h_out in units of
    a' = min(a_i, a_j). Pairs across periodic and sheared (Lees-Edwards) boundaries are found
    by the densus cell list; members of one clump are never paired.
    ambient_strain: the variant v_n -> v_n - h n.E.n (SPEC §3.2, LAMMPS lubricate/poly's
    form), E the strain rate of the imposed flow at the pair's mid-point; the flow is given as
    for StokesDrag (flow='shear' from the cell's velGrad, 'sinusoidal' with kappa, ...).
    squeeze: 'explicit' (the squeeze force of the current velocities, which needs a time step
    below the lubrication limit) or 'implicit' (densus' backward-Euler squeeze,
    LubricationSplitting with `tolerance` and `max_sweeps`, solved by the YADE engine for the
    velocities of the step's update: periodic YADE scenes, see implicit.py).
    walls: also the sphere-plane lubrication against YADE's Wall, Facet and Box bodies (the
    pair terms with one radius infinite, walls.py), always explicit, added to the spheres and
    (minus) to the wall bodies by the YADE engine (runner.py).
    """

    def __init__(self, eta=1.0, h_c=1e-3, h_out=0.5, log_term=True, ambient_strain=False,
                 flow="shear", kappa=None, samples=None, skin=0.3, squeeze="explicit",
                 tolerance=1e-3, max_sweeps=100, walls=True):
        self.walls = bool(walls)
        if squeeze not in ("explicit", "implicit"):
            raise ValueError(f"Lubrication: squeeze = {squeeze!r} is invalid: must be "
                             "'explicit' or 'implicit'")
        if not (0 < tolerance < 1):
            raise ValueError(f"Lubrication: tolerance = {tolerance} is invalid: must be in (0, 1)")
        if not (2 <= int(max_sweeps) <= 10000):
            raise ValueError(f"Lubrication: max_sweeps = {max_sweeps} is invalid: must be in "
                             "[2, 10000]")
        self.squeeze, self.tolerance, self.max_sweeps = squeeze, float(tolerance), int(max_sweeps)
        self.flow = flow if isinstance(flow, str) else type(flow).__name__
        if ambient_strain and not kernels.HAS_AMBIENT_STRAIN:
            raise ValueError("Lubrication(ambient_strain=True) is not available in this densus "
                             "build (densus.kernels.HAS_AMBIENT_STRAIN is False)")
        self.params = dict(eta=float(eta), h_c=float(h_c), h_out=float(h_out),
                           log_term=bool(log_term), ambient_strain=bool(ambient_strain))
        self.skin = float(skin)
        # The imposed flow, for its strain rate (ambient_strain only).
        self._strain = StokesDrag(flow, kappa, samples) if ambient_strain else None
        # Validates the parameters (ValueError naming the one at fault).
        self._batch = kernels.LubricationBatch(skin=self.skin, **self.params)

    def _box(self, spheres, cell):
        if cell.periodic:
            return list(cell.edges), cell.le_offset, cell.le_velocity, spheres.x
        # Open domain: a periodic box twice the extent of the spheres (plus the interaction
        # range) has no image within reach, so minimum images are the spheres themselves.
        lo, hi = spheres.x.min(axis=0), spheres.x.max(axis=0)
        reach = 2 * (1 + self.params["h_out"]) * float(spheres.radius.max()) + self.skin
        edges = 2 * (hi - lo) + 2 * reach + 1.0
        return list(edges), 0.0, 0.0, spheres.x - lo + reach

    def compute(self, spheres, cell, stress=False):
        edges, off, vel, x = self._box(spheres, cell)
        flow = self._strain.densus_flow(cell)[0] if self._strain is not None else None
        return self._batch.compute(edges, off, vel, x, spheres.v, spheres.w, spheres.radius,
                                   spheres.group, stress, flow)

    @property
    def builds(self):
        return self._batch.builds
