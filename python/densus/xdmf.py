"""XDMF sidecar of a run file, so ParaView and VisIt open the particle time series directly.

    /usr/bin/python3 -m densus.xdmf RUN.h5 [-o RUN.xdmf]     # PYTHONPATH=build/python

The .xdmf holds no data: every array is a reference into RUN.h5 (one hyperslab per
snapshot), so it is small and stays valid as long as RUN.h5 sits next to it. Written for
every finished run by densus.scenes.run; run it by hand for a live run (it lists the
snapshots complete at that moment) or a file of an older densus.

Grids: "particles" (every sphere: points with radius, species, velocity, angular_velocity,
stress, stress_contact, and wall in runs with walls; rod members included), "bodies" for rod runs (centres with
orientation quaternion w, x, y, z and velocity), each a temporal collection whose frames
carry the same name, and "box" (the periodic cell at its rest shape, as its 12 edges).
"""
import argparse
import os
import sys
from xml.sax.saxutils import escape

_NUMBER = {"f": "Float", "i": "Int", "u": "UInt"}


def _item(fname, path, shape, dtype):
    dims = " ".join(str(d) for d in shape)
    return (f'<DataItem Dimensions="{dims}" NumberType="{_NUMBER[dtype.kind]}" '
            f'Precision="{dtype.itemsize}" Format="HDF">{escape(fname)}:{path}</DataItem>')


def _slab(fname, path, shape, dtype, k):
    """Frame k of a time-series value [T, ...] as an XDMF hyperslab of shape [...]."""
    rank = len(shape)
    start = " ".join(["%d" % k] + ["0"] * (rank - 1))
    stride = " ".join(["1"] * rank)
    count = " ".join(["1"] + [str(d) for d in shape[1:]])
    inner = " ".join(str(d) for d in shape[1:])
    return (f'<DataItem ItemType="HyperSlab" Dimensions="{inner}" Type="HyperSlab">'
            f'<DataItem Dimensions="3 {rank}" Format="XML">{start} {stride} {count}</DataItem>'
            + _item(fname, path, shape, dtype) + "</DataItem>")


def _attribute(name, kind, body):
    return f'<Attribute Name="{name}" AttributeType="{kind}" Center="Node">{body}</Attribute>'


def _frames(group):
    """Snapshots complete in every per-particle series of `group` (live runs: the shortest)."""
    names = [n for n in ("position", "velocity", "angular_velocity", "stress", "stress_contact",
                         "orientation") if n in group]
    rows = min(min(len(group[n + "/step"]), len(group[n + "/time"]), len(group[n + "/value"]))
               for n in names)
    return names, rows


def _particle_grid(fname, g, label, k, names, time, constant):
    pos = g["position/value"]
    n = pos.shape[1]
    # Each frame carries the collection's name: ParaView's XDMF reader lists the frames by
    # their own names (its Grids list and hierarchy), so the H5MD group name ("all") must not
    # leak through.
    out = [f'<Grid Name="{label}" GridType="Uniform">',
           f'<Time Value="{time!r}"/>',
           f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}" NodesPerElement="1"/>',
           '<Geometry GeometryType="XYZ">' +
           _slab(fname, pos.name, pos.shape, pos.dtype, k) + "</Geometry>"]
    for name, kind in constant:
        if name in g:
            d = g[name]
            out.append(_attribute(name, kind, _item(fname, d.name, d.shape, d.dtype)))
    kinds = {"velocity": "Vector", "angular_velocity": "Vector", "stress": "Tensor",
             "stress_contact": "Tensor", "orientation": "Matrix"}
    for name in names:
        if name == "position":
            continue
        d = g[name + "/value"]
        shape = d.shape
        body = _slab(fname, d.name, shape, d.dtype, k)
        if kinds[name] == "Tensor":  # [N, 3, 3] read as N x 9 components
            body = body.replace(f'Dimensions="{n} 3 3" Type', f'Dimensions="{n} 9" Type', 1)
        out.append(_attribute(name, kinds[name], body))
    out.append("</Grid>")
    return "".join(out)


# The 12 edges of the box as corner pairs; corner c = x + 2 y + 4 z (bits of c pick 0 or L).
_BOX_EDGES = [(c, c | bit) for bit in (1, 2, 4) for c in range(8) if not c & bit]


def _box_grid(edges):
    """The periodic cell [0, Lx] x [0, Ly] x [0, Lz] as its 12 edges (line segments): drawn as
    an outline in any representation, where a Hexahedron cell is drawn as an opaque block
    hiding the particles (Surface) and its corners as 8 more particles (Point Gaussian)."""
    lx, ly, lz = (float(e) for e in edges)
    corners = [(x, y, z) for z in (0, lz) for y in (0, ly) for x in (0, lx)]
    pts = " ".join(f"{x!r} {y!r} {z!r}" for x, y, z in corners)
    lines = " ".join(f"{a} {b}" for a, b in _BOX_EDGES)
    return ('<Grid Name="box" GridType="Uniform">'
            f'<Topology TopologyType="Polyline" NumberOfElements="{len(_BOX_EDGES)}" '
            'NodesPerElement="2">'
            f'<DataItem Dimensions="{len(_BOX_EDGES)} 2" NumberType="Int" Format="XML">{lines}'
            '</DataItem></Topology><Geometry GeometryType="XYZ">'
            f'<DataItem Dimensions="8 3" NumberType="Float" Precision="8" Format="XML">{pts}'
            "</DataItem></Geometry></Grid>")


def _box(edges):
    """The box outline: one grid, or (pressure control: box/edges is an H5MD time series)
    one per snapshot in a temporal collection."""
    import h5py
    if not isinstance(edges, h5py.Group):
        return _box_grid(edges[...])
    times, values = edges["time"][...], edges["value"][...]
    grids = [_box_grid(v).replace('<Grid Name="box" GridType="Uniform">',
                                  f'<Grid Name="box" GridType="Uniform"><Time Value="{float(t)!r}"/>', 1)
             for t, v in zip(times, values)]
    return ('<Grid Name="box" GridType="Collection" CollectionType="Temporal">' +
            "".join(grids) + "</Grid>")


def write_xdmf(run, out=None):
    """Writes the sidecar of `run` (default: run with .xdmf) and returns its path."""
    import h5py
    out = out or os.path.splitext(run)[0] + ".xdmf"
    fname = os.path.relpath(os.path.abspath(run), os.path.dirname(os.path.abspath(out)))
    try:
        f = h5py.File(run, "r", swmr=True)
    except OSError:
        f = h5py.File(run, "r")
    with f:
        if "particles/all/position" not in f:
            raise ValueError(f"{run} is not a densus run file (no /particles/all/position)")
        parts = ['<?xml version="1.0" ?>', '<Xdmf Version="2.0">', '<Domain>',
                 _box(f["particles/all/box/edges"])]
        for gname, constant in (("particles/all", (("radius", "Scalar"), ("species", "Scalar"),
                                                   ("mass", "Scalar"), ("body", "Scalar"),
                                                   ("wall", "Scalar"))),
                                ("particles/bodies", (("mass", "Scalar"),))):
            if gname not in f:
                continue
            g = f[gname]
            names, rows = _frames(g)
            times = g["position/time"][:rows]
            label = "particles" if gname.endswith("all") else "bodies"
            parts.append(f'<Grid Name="{label}" GridType="Collection" CollectionType="Temporal">')
            for k in range(rows):
                parts.append(_particle_grid(fname, g, label, k, names, float(times[k]),
                                            constant))
            parts.append("</Grid>")
        parts += ["</Domain>", "</Xdmf>", ""]
    tmp = out + ".tmp"
    with open(tmp, "w") as fo:
        fo.write("\n".join(parts))
    os.replace(tmp, out)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m densus.xdmf", description=__doc__,
                                 formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run", help="densus run file (.h5)")
    ap.add_argument("-o", "--output", default=None, help="default: RUN with .xdmf")
    a = ap.parse_args(argv)
    try:
        print(write_xdmf(a.run, a.output))
    except (OSError, ValueError, KeyError) as e:
        print(f"densus.xdmf: error: {a.run}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
