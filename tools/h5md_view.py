#!/usr/bin/python3
"""H5MD view of a densus run for MDAnalysis: a small .h5md file next to RUN.h5 whose particle
data are HDF5 external links into RUN.h5 (no copy) and whose box is a time series of
triclinic edge vectors, the form MDAnalysis' H5MDReader (2.4) requires.

    /usr/bin/python3 tools/h5md_view.py RUN.h5 [-o RUN.h5md] [--group all|bodies]

then, in Python (densus uses reduced units, a = eta = rho = 1, which MDAnalysis cannot
convert, hence convert_units=False):

    import MDAnalysis as mda
    u = mda.Universe.empty(N)        # N = the run's particles (or bodies)
    u.load_new("RUN.h5md", format="H5MD", convert_units=False)

Why a view: the run file stores the box as a fixed `box/edges` [3] plus a time series
`box/lees_edwards_offset` (both H5MD 1.1), and MDAnalysis 2.4 reads only `box/edges/value`
[T, 3, 3]; it fails on the run file itself with a KeyError. The view writes, for every
snapshot k, the edge vectors a = (Lx, 0, 0), b = (d_k, Ly, 0), c = (0, 0, Lz), d_k the
Lees-Edwards offset brought into [-Lx/2, Lx/2) (same lattice): the sheared periodic lattice,
so MDAnalysis' minimum-image distances are the Lees-Edwards ones. Positions stay as stored
(wrapped into the orthogonal box, which is also a unit cell of that lattice). Observables are
left out: MDAnalysis would index them by snapshot number, and they are sampled on their own
steps. Keep the view next to RUN.h5 (the links are relative) and make it for a finished run.
"""
import argparse
import os
import sys

import h5py
import numpy as np


def write_view(run, out=None, group="all"):
    """Writes the view of particle group `group` of `run` (default RUN.h5md); returns its path."""
    out = out or os.path.splitext(run)[0] + ".h5md"
    # External links are resolved relative to the view's folder (HDF5 tries the target
    # name relative to the linking file's directory), so link by the run's relative path.
    target = os.path.relpath(os.path.abspath(run), os.path.dirname(os.path.abspath(out)))
    with h5py.File(run, "r") as f:
        src = f"particles/{group}"
        if f"{src}/position" not in f:
            raise ValueError(f"{run} has no /{src}/position (not a densus run, or no {group})")
        le = f["particles/all/box/lees_edwards_offset"]
        pos = f[f"{src}/position"]
        steps = pos["step"][...]
        edges = f[f"{src}/box/edges"][...]
        # The offset series is sampled with the snapshots; take it at the snapshot steps.
        le_steps = le["step"][...]
        idx = np.minimum(np.searchsorted(le_steps, steps), len(le_steps) - 1)
        if len(le_steps) == 0 or np.any(le_steps[idx] != steps):
            raise ValueError(f"{run}: lees_edwards_offset is not sampled at every snapshot step")
        d = le["value"][...][idx]
        d = d - edges[0] * np.floor(d / edges[0] + 0.5)
        vectors = np.zeros((len(steps), 3, 3))
        vectors[:, 0, 0], vectors[:, 1, 0], vectors[:, 1, 1], vectors[:, 2, 2] = (
            edges[0], d, edges[1], edges[2])
        series = [n for n in ("position", "velocity") if n in f[src]]
        meta = {k: dict(f[f"h5md/{k}"].attrs) for k in ("author", "creator")}
        version = f["h5md"].attrs["version"]
        boundary = f[f"{src}/box"].attrs["boundary"]
    tmp = out + ".tmp"
    with h5py.File(tmp, "w") as v:
        h = v.create_group("h5md")
        h.attrs["version"] = version
        for k, attrs in meta.items():
            g = h.create_group(k)
            for name, value in attrs.items():
                g.attrs[name] = value
        g = v.create_group(f"particles/{group}")
        for name in series:
            e = g.create_group(name)
            for part in ("step", "time", "value"):
                e[part] = h5py.ExternalLink(target, f"/{src}/{name}/{part}")
        box = g.create_group("box")
        box.attrs["dimension"] = 3
        box.attrs["boundary"] = boundary
        e = box.create_group("edges")
        # H5MD: a time-dependent box shares step and time with the positions.
        e["step"] = h5py.ExternalLink(target, f"/{src}/position/step")
        e["time"] = h5py.ExternalLink(target, f"/{src}/position/time")
        e["value"] = vectors
    os.replace(tmp, out)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="tools/h5md_view.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run", help="finished densus run file (.h5)")
    ap.add_argument("-o", "--output", default=None, help="default: RUN with .h5md")
    ap.add_argument("--group", default="all", choices=("all", "bodies"),
                    help="particle group: every sphere (all) or the rods' centres (bodies)")
    a = ap.parse_args(argv)
    try:
        print(write_view(a.run, a.output, a.group))
    except (OSError, ValueError, KeyError) as e:
        print(f"h5md_view: error: {a.run}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
