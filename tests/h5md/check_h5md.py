"""H5MD tests: the H5MD 1.1 layout of a run file (h5py), and MDAnalysis' H5MD reader on it.

    PYTHONPATH=build/python /usr/bin/python3 tests/h5md/check_h5md.py layout WORKDIR
    PYTHONPATH=build/python /usr/bin/python3 tests/h5md/check_h5md.py mdanalysis WORKDIR

Both make a short sphere run (layout: a rod run too) in WORKDIR. `mdanalysis` checks what
MDAnalysis reads of the run file itself (it cannot: see docs/FILE_FORMAT.md) and of its view
from tools/h5md_view.py: atoms, frames, positions, velocities, times, steps and the sheared box
against h5py, and MDAnalysis' minimum-image distances against the Lees-Edwards ones. Exits
77 (ctest skip) when MDAnalysis is not installed, 1 on any mismatch.
"""
import os
import subprocess
import sys
import warnings

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..", "..")
VIEW = os.path.join(ROOT, "tools", "h5md_view.py")
sys.path.insert(0, os.path.join(HERE, ".."))
from short_runs import RUNS, check, failures, make_run  # noqa: E402


def is_str(v):
    return isinstance(v, (str, bytes))


def time_series(f):
    """Every H5MD time-series element (a group holding a `value` dataset) of the file."""
    found = []
    f.visititems(lambda name, obj: found.append(name)
                 if isinstance(obj, h5py.Group) and isinstance(obj.get("value"), h5py.Dataset)
                 else None)
    return found


def check_layout(h5):
    """H5MD 1.1 (https://www.nongnu.org/h5md/h5md.html): the h5md group, the particle groups
    and their boxes, every time series, and the units of the units module."""
    with h5py.File(h5, "r") as f:
        h = f.get("h5md")
        if not check(isinstance(h, h5py.Group), f"{h5}: no /h5md group"):
            return
        v = h.attrs.get("version")
        check(v is not None and np.issubdtype(np.asarray(v).dtype, np.integer)
              and list(np.asarray(v)) == [1, 1], f"/h5md version {v!r}, want integer [1, 1]")
        check("author" in h and is_str(h["author"].attrs.get("name")),
              "/h5md/author lacks a string attribute name")
        check("creator" in h and is_str(h["creator"].attrs.get("name"))
              and is_str(h["creator"].attrs.get("version")),
              "/h5md/creator lacks string attributes name and version")
        check(f["h5md/creator"].attrs.get("name") == "densus", "creator name is not densus")
        dt = float(f["parameters"].attrs["dt"])
        groups = list(f["particles"])
        check("all" in groups, f"/particles has {groups}, no all")
        n_all = f["particles/all/position/value"].shape[1]
        for g in groups:
            p = f[f"particles/{g}"]
            box = p.get("box")
            if not check(isinstance(box, h5py.Group), f"/particles/{g} has no box group"):
                continue
            check(box.attrs.get("dimension") == 3, f"/particles/{g}/box dimension "
                  f"{box.attrs.get('dimension')!r}, want 3")
            b = [x.decode() if isinstance(x, bytes) else x for x in box.attrs.get("boundary", [])]
            check(b == ["periodic"] * 3, f"/particles/{g}/box boundary {b}, want periodic x3")
            e = box.get("edges")
            check(isinstance(e, h5py.Dataset) and e.shape == (3,) and np.all(e[...] > 0),
                  f"/particles/{g}/box/edges is not a fixed positive [3] dataset")
            check(np.array_equal(e[...], f["particles/all/box/edges"][...]),
                  f"/particles/{g}/box/edges differs from /particles/all/box/edges")
            n = p["position/value"].shape[1]
            for name in ("position", "velocity"):
                check(p[f"{name}/value"].shape[1:] == (n, 3),
                      f"/particles/{g}/{name}/value {p[f'{name}/value'].shape}, want [T, {n}, 3]")
            for name in ("radius", "species", "mass", "body"):
                if name in p:
                    check(p[name].shape == (n,), f"/particles/{g}/{name} {p[name].shape}")
            if g == "all":
                check(n == n_all, "all: particle count")
        series = time_series(f)
        check(len(series) >= 12, f"only {len(series)} time series")
        for name in series:
            e = f[name]
            check("step" in e and "time" in e, f"/{name} lacks step or time")
            if "step" not in e or "time" not in e:
                continue
            step, time, value = e["step"], e["time"], e["value"]
            check(np.issubdtype(step.dtype, np.integer) and step.ndim == 1,
                  f"/{name}/step {step.dtype} {step.shape}, want integer [T]")
            check(np.issubdtype(time.dtype, np.floating) and time.ndim == 1,
                  f"/{name}/time {time.dtype} {time.shape}, want float [T]")
            # A finished run: every sample whole.
            check(len(step) == len(time) == value.shape[0] > 0,
                  f"/{name}: {len(step)} steps, {len(time)} times, {value.shape[0]} values")
            s, t = step[...], time[...]
            check(np.all(np.diff(s) > 0), f"/{name}/step not increasing")
            check(np.allclose(t, s * dt, rtol=1e-12, atol=1e-12),
                  f"/{name}/time is not step x dt (dt {dt})")
            if name.startswith("particles/"):
                # Per-particle series and the Lees-Edwards offset go with the snapshots.
                group = "/".join(name.split("/")[:2])
                check(np.array_equal(s, f[group + "/position/step"][...]),
                      f"/{name}/step differs from /{group}/position/step")
        # Units (H5MD units module): densus works in reduced units (a = eta = rho = 1) and
        # declares no units module, so no element may carry a `unit` attribute, which would
        # claim a physical unit; with the module, each would have to be a string.
        has_module = "modules" in h and "units" in h["modules"]
        units = []
        f.visititems(lambda name, obj: units.append(name) if "unit" in obj.attrs else None)
        if has_module:
            for name in units:
                check(is_str(f[name].attrs["unit"]), f"/{name} unit is not a string")
        else:
            check(units == [], f"unit attributes without the units module: {units}")
        print(f"{os.path.basename(h5)}: H5MD 1.1 layout, {len(groups)} particle group(s), "
              f"{len(series)} time series checked")


def min_image_le(x, L, d):
    """Lees-Edwards minimum-image separations x[j] - x[i] (offset d of the image above)."""
    r = x[None, :, :] - x[:, None, :]
    ny = np.round(r[..., 1] / L[1])
    r[..., 0] -= ny * d
    r[..., 1] -= ny * L[1]
    r[..., 0] -= L[0] * np.round(r[..., 0] / L[0])
    r[..., 2] -= L[2] * np.round(r[..., 2] / L[2])
    return np.linalg.norm(r, axis=-1)


def check_mdanalysis(h5):
    import MDAnalysis as mda
    from MDAnalysis.lib.distances import distance_array
    with h5py.File(h5, "r") as f:
        g = f["particles/all"]
        pos, vel = g["position/value"][...], g["velocity/value"][...]
        steps, times = g["position/step"][...], g["position/time"][...]
        L = g["box/edges"][...]
        le = g["box/lees_edwards_offset/value"][...]
    T, n = pos.shape[:2]
    # The run file itself: MDAnalysis 2.4 asks for units, then for box/edges as a time
    # series. Documented in docs/FILE_FORMAT.md; should a later MDAnalysis read it, check it.
    try:
        u = mda.Universe.empty(n)
        u.load_new(h5, format="H5MD")
        print("MDAnalysis reads the run file with its units")
    except ValueError as e:
        check("units" in str(e), f"MDAnalysis on {h5}: unexpected ValueError {e}")
    try:
        u = mda.Universe.empty(n)
        u.load_new(h5, format="H5MD", convert_units=False)
        direct = True
    except KeyError as e:
        print(f"MDAnalysis {mda.__version__} cannot read the run file itself "
              f"(box/edges is not a time series: KeyError {e}); reading its view")
        direct = False
    if direct:
        check(False, "MDAnalysis now reads the run file directly: check it and update "
              "docs/FILE_FORMAT.md")
    view = subprocess.run([sys.executable, VIEW, h5], check=True, capture_output=True,
                          text=True).stdout.strip()
    u = mda.Universe.empty(n)
    u.load_new(view, format="H5MD", convert_units=False)
    tr = u.trajectory
    check(tr.n_atoms == n and len(u.atoms) == n, f"MDAnalysis: {tr.n_atoms} atoms, .h5 {n}")
    check(tr.n_frames == T, f"MDAnalysis: {tr.n_frames} frames, .h5 {T}")
    worst = {"position": 0.0, "velocity": 0.0, "distance": 0.0}
    for k, ts in enumerate(tr):
        # MDAnalysis holds coordinates in float32.
        worst["position"] = max(worst["position"], np.abs(ts.positions - pos[k]).max())
        worst["velocity"] = max(worst["velocity"], np.abs(ts.velocities - vel[k]).max())
        check(ts.frame == k and ts.data["step"] == steps[k] and abs(ts.time - times[k]) < 1e-12,
              f"frame {k}: MDAnalysis frame {ts.frame}, step {ts.data['step']}, time {ts.time}"
              f"; .h5 step {steps[k]}, time {times[k]}")
        d = le[k] - L[0] * np.floor(le[k] / L[0] + 0.5)
        b = np.hypot(d, L[1])
        gamma = np.degrees(np.arccos(d / b))
        want = [L[0], b, L[2], 90.0, 90.0, gamma]
        check(np.allclose(ts.dimensions, want, rtol=1e-6, atol=1e-4),
              f"frame {k}: MDAnalysis box {ts.dimensions}, want {want}")
        if k in (0, T - 1):
            # MDAnalysis' periodic distances in this triclinic box are the Lees-Edwards ones.
            ours = min_image_le(pos[k], L, le[k])
            theirs = distance_array(ts.positions, ts.positions, box=ts.dimensions)
            near = ours < 0.4 * L.min()
            worst["distance"] = max(worst["distance"], np.abs(theirs - ours)[near].max())
    check(worst["position"] < 1e-6 * L.max(), f"positions differ by {worst['position']:.3g}")
    check(worst["velocity"] < 1e-6, f"velocities differ by {worst['velocity']:.3g}")
    check(worst["distance"] < 1e-4, f"minimum-image distances differ by {worst['distance']:.3g}")
    check(le[-1] > 0.01, f"the run's Lees-Edwards offset {le[-1]} is too small to test the box")
    print(f"MDAnalysis {mda.__version__} on {os.path.basename(view)}: {tr.n_atoms} atoms, "
          f"{tr.n_frames} frames; max |diff| position {worst['position']:.2g}, velocity "
          f"{worst['velocity']:.2g}, minimum-image distance {worst['distance']:.2g}; last box "
          f"{np.round(tr[-1].dimensions, 4).tolist()}")


def main():
    mode = sys.argv[1]
    work = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else f"h5md_{mode}")
    if mode == "mdanalysis":
        # MDAnalysis 2.4 on Python 3.11 warns of xdrlib (deprecated) on its first Universe.
        warnings.filterwarnings("ignore", category=DeprecationWarning)
        try:
            import MDAnalysis  # noqa: F401
        except ImportError:
            print("SKIP: MDAnalysis not installed (apt-get install python3-mdanalysis)")
            return 77
    os.makedirs(work, exist_ok=True)
    if mode == "layout":
        for label in RUNS:
            check_layout(make_run(work, label))
    else:
        check_mdanalysis(make_run(work, "spheres"))
    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print(f"h5md {mode}: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
