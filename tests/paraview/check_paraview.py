"""ParaView test: short sphere and rod runs opened by pvbatch through their .xdmf sidecars.

    PYTHONPATH=build/python /usr/bin/python3 tests/paraview/check_paraview.py WORKDIR

Makes the two runs in WORKDIR, runs pv_check.py under pvbatch (offscreen through xvfb-run),
then checks what ParaView read against the .h5 (h5py): grids, arrays, particle and body
numbers, time steps, positions, velocities, stresses and orientations of the first and last
frames, the box as 12 edges of the right lengths; and that the saved pictures are not blank
(particles coloured by velocity, box an outline). Exits 77 (ctest skip) when pvbatch or
xvfb-run is missing, 1 on any mismatch.
"""
import json
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
VTK_POLY_VERTEX, VTK_LINE, VTK_POLY_LINE = 2, 3, 4
sys.path.insert(0, os.path.join(HERE, ".."))
from short_runs import RUNS, check, failures, make_run  # noqa: E402


def close(a, b, what, tol=1e-12):
    a, b = np.asarray(a, float), np.asarray(b, float)
    check(a.shape == b.shape and np.allclose(a, b, rtol=tol, atol=tol),
          f"{what}: ParaView {a.shape} vs .h5 {b.shape}"
          + (f", max |diff| {np.abs(a - b).max():.3g}" if a.shape == b.shape else ""))


def check_particles(name, blk, g, k, members):
    """Block `blk` (what ParaView read of frame k) against H5MD group g."""
    n = g["position/value"].shape[1]
    if blk is None:
        check(False, f"{name}: frame {k}: ParaView read no points")
        return
    check(len(blk["points"]) == n and blk["cells"] == n,
          f"{name}: frame {k}: {len(blk['points'])} points, {blk['cells']} cells, .h5 has {n}")
    check(blk["cell_types"] == [VTK_POLY_VERTEX], f"{name}: cell types {blk['cell_types']}")
    close(blk["points"], g["position/value"][k], f"{name}: frame {k}: positions")
    close(blk["arrays"].get("velocity", []), g["velocity/value"][k], f"{name}: frame {k}: velocity")
    close(blk["arrays"].get("stress", []), g["stress/value"][k].reshape(n, 9),
          f"{name}: frame {k}: stress (9 components)")
    if members:
        close(blk["arrays"].get("radius", []), g["radius"][...], f"{name}: radius")
        close(blk["arrays"].get("species", []), g["species"][...], f"{name}: species")
    else:
        close(blk["arrays"].get("orientation", []), g["orientation/value"][k],
              f"{name}: frame {k}: orientation quaternions")


def check_run(label, h5, rep):
    with h5py.File(h5, "r") as f:
        parts = f["particles/all"]
        rods = "particles/bodies" in f
        frames = len(parts["position/time"])
        print(f"{label}: {parts['position/value'].shape[1]} particles, "
              + (f"{f['particles/bodies/position/value'].shape[1]} bodies, " if rods else "")
              + f"{frames} frames; ParaView: {len(rep['times'])} time steps")
        # The reader lists each frame of a temporal collection under the collection's name
        # (particles, particles[1], ...): the base names are the grids a user ticks.
        bases = [re.sub(r"\[\d+\]$", "", s) for s in rep["grids"]]
        want = {"particles", "box"} | ({"bodies"} if rods else set())
        check(set(bases) == want, f"{label}: grids {sorted(set(bases))}, want {sorted(want)}")
        check(bases.count("particles") == frames,
              f"{label}: {bases.count('particles')} particles frames, .h5 has {frames}")
        if rods:
            check(bases.count("bodies") == frames, f"{label}: bodies frames")
        arrays = {"radius", "species", "mass", "velocity", "angular_velocity", "stress",
                  "stress_contact"} | ({"body", "orientation"} if rods else set())
        check(arrays <= set(rep["point_arrays"]),
              f"{label}: arrays {rep['point_arrays']} lack {sorted(arrays - set(rep['point_arrays']))}")
        close(rep["times"], parts["position/time"][...], f"{label}: time steps")
        for key, k in (("first", 0), ("last", frames - 1)):
            check_particles(f"{label}/particles", rep[key].get("particles"), parts, k, True)
            if rods:
                check_particles(f"{label}/bodies", rep[key].get("bodies"),
                                f["particles/bodies"], k, False)
        box = rep["last"].get("box")
        edges = parts["box/edges"][...]
        if box is None:
            check(False, f"{label}: no box block")
        else:
            pts = np.array(box["points"])
            close(pts.min(axis=0), [0, 0, 0], f"{label}: box lower corner")
            close(pts.max(axis=0), edges, f"{label}: box upper corner")
            check(box["cells"] == 12 and set(box["cell_types"]) <= {VTK_LINE, VTK_POLY_LINE},
                  f"{label}: box is {box['cells']} cells of types {box['cell_types']}, "
                  "want 12 line segments (an outline)")
            segs = [pts[c[-1]] - pts[c[0]] for c in box["cell_points"] if len(c) == 2]
            lengths = sorted(np.round(np.abs(s).max(), 9) for s in segs
                             if np.count_nonzero(np.abs(s) > 1e-12) == 1)
            check(lengths == sorted(np.round(list(edges) * 4, 9)),
                  f"{label}: box edges are not the 12 axis-parallel edges of {edges}")
    check(rep["colour_by"] == "velocity", f"{label}: coloured by {rep['colour_by']}")
    png, pbox = rep["png"], rep["png_box"]
    print(f"{label}: {label}.png {png}; {label}_box.png {pbox}")
    # A velocity colour map over ~100 shaded spheres gives thousands of colours; a blank or
    # single-colour picture a handful.
    check(png["distinct_colours"] > 500 and png["ink_fraction"] > 0.15,
          f"{label}.png looks blank: {png}")
    # An outline: some ink, but the middle of the picture (inside the box) stays empty.
    check(pbox["ink_fraction"] > 0.005 and pbox["ink_fraction_middle"] < 0.1,
          f"{label}_box.png is not an outline: {pbox}")


def main():
    work = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else "paraview_test")
    pvbatch, xvfb = shutil.which("pvbatch"), shutil.which("xvfb-run")
    if not pvbatch or not xvfb:
        print("SKIP: pvbatch or xvfb-run not installed "
              "(apt-get install paraview python3-paraview xvfb xauth libgl1-mesa-dri)")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    for label in RUNS:
        h5 = make_run(work, label)
        xdmf = h5[:-3] + ".xdmf"
        check(os.path.exists(xdmf), f"{label}: the run wrote no {xdmf}")
        out = os.path.join(work, label + ".json")
        # -noreset: pvbatch connects to the X server more than once, and Xvfb resets when its
        # last client leaves, refusing connections meanwhile ("bad X server connection", about
        # one start in three here). One retry for that message alone, should it still happen.
        for attempt in range(2):
            r = subprocess.run([xvfb, "-a", "-s", "-noreset -screen 0 1024x768x24", pvbatch,
                                os.path.join(HERE, "pv_check.py"), xdmf, out,
                                os.path.join(work, label)],
                               env=env, timeout=300, capture_output=True, text=True)
            if r.returncode == 0 or "bad X server connection" not in r.stderr:
                break
            print(f"{label}: pvbatch found no X server, retrying")
        if r.returncode != 0 or not os.path.exists(out):
            print(r.stdout[-3000:], "\n".join(l for l in r.stderr.splitlines()
                                              if not re.match(r"\s*\d+\s+0x", l))[-3000:])
            check(False, f"{label}: pvbatch failed (exit {r.returncode})")
            continue
        with open(out) as fo:
            check_run(label, h5, json.load(fo))
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("paraview: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
