"""yade-pkg/examples/couette_walls.py end to end under the real yade binary, at a tiny size:
the run between two moving YADE walls writes a file that `densus-analyze profiles` reads,
/parameters describe the gap, the spheres stay between the walls, and the mean velocity
profile rises monotonically across the gap, the walls' stresses are recorded with the signs
of Couette flow; bad options exit 2 naming the option."""
import csv
import os
import subprocess

import h5py
import numpy as np

import reference as ref

SCRIPT = os.path.join(ref.ROOT, "yade-pkg", "examples", "couette_walls.py")
ANALYZE = os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(ref.ROOT, "build")),
                       "analysis", "densus-analyze")


def yade(*args):
    return subprocess.run(["yade", "-n", "-j1", "-x", SCRIPT, *args], capture_output=True,
                          text=True, timeout=300)


def test_couette_between_walls(tmp_path):
    out = str(tmp_path / "c.h5")
    r = yade("n=80", "strain=0.1", f"out={out}")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    with h5py.File(out) as f:
        prm = f["parameters"].attrs
        lo, hi, V = prm["y_bottom"], prm["y_top"], prm["wall_speed"]
        assert prm["walls"] == "couette" and prm["flow"] == "couette"
        assert np.isclose(hi - lo, prm["gap"])
        assert np.isclose(prm["max_shear_rate"], 2 * V / prm["gap"])
        y = f["particles/all/position/value"][-1][:, 1]
        a = f["particles/all/radius"][:]
        # no sphere went through a wall (overlaps of a contact at most)
        assert np.all(y - a > lo - 0.05) and np.all(y + a < hi + 0.05), (y.min(), y.max())
        # the walls' stresses, sampled with the observables: the suspension, dragged toward
        # U (faster than the bottom wall, slower than the top one) pulls the bottom wall
        # along +x and the top one along -x, and presses on both
        o = f["observables"]
        np.testing.assert_array_equal(o["wall_stress_bottom/step"][...], o["stress/step"][...])
        tb, tt = o["wall_stress_bottom/value"][...], o["wall_stress_top/value"][...]
        assert tb[:, 0].mean() > 0 > tt[:, 0].mean(), (tb[:, 0].mean(), tt[:, 0].mean())
        assert tb[:, 1].mean() < 0 < tt[:, 1].mean(), (tb[:, 1].mean(), tt[:, 1].mean())
    prof = str(tmp_path / "p.h5")
    table = str(tmp_path / "p.csv")
    r = subprocess.run([ANALYZE, "profiles", out, "-o", prof, "--csv", table, "--bin-width", "3",
                        "--t-start", "0"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    with open(table) as fh:
        rows = [row for row in csv.DictReader(fh) if float(row["n"]) > 0]
    assert len(rows) >= 3
    ux = [float(row["ux"]) for row in rows]
    # densus' frame: u_x = 0 at the middle of the cell, which is the middle of the gap
    assert all(b > a for a, b in zip(ux, ux[1:])), ux
    assert ux[0] < 0 < ux[-1] and max(abs(u) for u in ux) < V, (ux, V)


def test_bad_option_exits_2():
    r = yade("margin=1")
    assert r.returncode == 2
    assert "margin = 1 is invalid" in r.stderr
