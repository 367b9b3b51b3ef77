"""The x-momentum balance of real wall-bounded runs against their walls (`densus-analyze
balance` on the profile of a channel and a Couette run, docs/ANALYSIS.md §5c): it closes with
the recorded wall stresses and drag, and it does not with the drag or the walls' stresses
left out; the profile file and a seed average carry the walls."""
import json
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
KOLMOGOROV = os.path.join(ROOT, "scripts", "kolmogorov.py")
BUILD = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))
ANALYZE = os.path.join(BUILD, "analysis", "densus-analyze")
# gap 15.6 between walls 4.2 thick; wall shear rate ~0.005, strain 2 (about 80k steps)
COMMON = ["--phi", "0.45", "--box", "10", "24", "10", "--strain", "2", "--snapshot-every",
          "400", "--profile-every", "400", "--observable-every", "20", "--seed", "3",
          "--quiet", "--threads", "1"]


def analyze(*args, check=True):
    return subprocess.run([ANALYZE, *args], capture_output=True, text=True, check=check)


def profiled_run(tmp, name, *flow):
    run, prof = str(tmp / f"{name}.h5"), str(tmp / f"{name}.profiles.h5")
    subprocess.run([sys.executable, KOLMOGOROV, *COMMON, *flow, "--out", run], check=True,
                   capture_output=True, text=True)
    out = analyze("profiles", run, "-o", prof).stdout
    return run, prof, out


@pytest.fixture(scope="module")
def channel(tmp_path_factory):
    return profiled_run(tmp_path_factory.mktemp("wallbal"), "channel", "--walls", "channel",
                        "--u-max", "0.02")


def balance(tmp, prof, *options):
    prefix = str(tmp / "bal")
    r = analyze("balance", prof, "-o", prefix, *options)
    with open(prefix + ".json") as f:
        return json.load(f)[prof], r.stdout


def altered(tmp, prof, name, change):
    """A copy of the profile file with `change(h5 file)` applied."""
    out = str(tmp / name)
    shutil.copy(prof, out)
    with h5py.File(out, "r+") as f:
        change(f)
    return out


def test_channel_closes_and_fails_without_the_drag_or_the_walls(channel, tmp_path):
    run, prof, out = channel
    assert "balance: closes against the walls" in out
    b, text = balance(tmp_path, prof, "--plot")
    assert b["closes"] == 1 and b["walls"] == "yes" and b["flow"] == "channel"
    for z in ("z_bottom", "z_top", "z_drag"):
        assert abs(b[z]) <= 3, (z, b)
    # the profiles' stresses are real numbers, not zeros that close trivially: the drag
    # pushes the suspension along +x and both walls hold it back
    drag = b["drag_per_area_walls"]["value"]
    assert drag > 10 * b["drag_per_area_walls"]["error"] > 0
    assert b["tau_bottom_walls"]["value"] > 0 and b["tau_top_walls"]["value"] > 0
    assert b["drag_per_area_profile"]["value"] == pytest.approx(drag, rel=0.2)
    assert "shear stress on the bottom wall" in text
    assert os.path.exists(str(tmp_path / "bal.png")) and os.path.exists(str(tmp_path / "bal.csv"))
    # the walls' record is the run's observables averaged over the profile's window
    with h5py.File(run, "r") as r, h5py.File(prof, "r") as p:
        t0, t1 = p.attrs["t_start"], p.attrs["t_end"]
        o = r["observables/wall_stress_bottom"]
        t = o["time"][...]
        window = (t >= t0) & (t <= t1)
        assert p["walls"].attrs["n_samples"] == window.sum()
        np.testing.assert_allclose(p["walls/stress_bottom"][...],
                                   o["value"][...][window].mean(axis=0), rtol=1e-12)
        assert p["walls"].attrs["flow"] == "channel" and p["walls"].attrs["u_max"] == 0.02
    # the drag left out (l_d so large that f = 0): the interior stress misses both walls
    no_drag = altered(tmp_path, prof, "no_drag.h5", lambda f: f.attrs.modify("drag_length", 1e12))
    b, _ = balance(tmp_path, no_drag)
    assert b["closes"] == 0 and abs(b["z_drag"]) > 3 and abs(b["z_bottom"]) > 3, b

    # the walls' shear stresses left out
    def zero_shear(f):
        for name in ("stress_bottom", "stress_top"):
            v = f["walls"][name][...]
            v[0] = 0.0
            f["walls"][name][...] = v
    b, _ = balance(tmp_path, altered(tmp_path, prof, "no_walls.h5", zero_shear))
    assert b["closes"] == 0 and abs(b["z_bottom"]) > 3 and abs(b["z_top"]) > 3, b


def test_couette_closes(tmp_path):
    _, prof, out = profiled_run(tmp_path, "couette", "--walls", "couette", "--wall-speed", "0.02")
    b, _ = balance(tmp_path, prof)
    assert b["closes"] == 1, b
    # Couette: the walls take opposite shear stresses (the suspension's), their sum the drag
    tb, tt = b["tau_bottom_walls"]["value"], b["tau_top_walls"]["value"]
    assert tb > 0 > tt and abs(tb + tt) < 0.5 * tb
    # the y balance: the gap's sigma_yy is the walls' normal stress (compressive)
    assert b["sigma_yy_profile"]["value"] < 0
    assert abs(b["z_normal_bottom"]) < 3 and abs(b["z_normal_top"]) < 3, b


def test_seed_average_and_refusals(channel, tmp_path):
    run, prof, _ = channel
    # a run averaged with its own profile (an average keeps /walls and wall_region)
    avg = str(tmp_path / "avg.h5")
    analyze("profiles", prof, run, "-o", avg)
    with h5py.File(avg, "r") as a, h5py.File(prof, "r") as p:
        assert a["walls"].attrs["n_samples"] == 2 * p["walls"].attrs["n_samples"]
        np.testing.assert_array_equal(a["profiles/wall_region"][...],
                                      p["profiles/wall_region"][...])
    b, _ = balance(tmp_path, avg)
    assert b["closes"] == 1
    r = analyze("balance", prof, "--max-z", "0", "-o", str(tmp_path / "z0"), check=False)
    assert r.returncode == 2
    assert "--max-z: 0 is out of range; allowed: 0 < max-z <= 1e6" in r.stderr
    r = analyze("balance", prof, "--max-z", "three", "-o", str(tmp_path / "z0"), check=False)
    assert r.returncode == 2 and "--max-z: three is not a number" in r.stderr
    # a run file without the wall observables: the profile says so, balance refuses
    bare = str(tmp_path / "bare.h5")
    shutil.copy(run, bare)
    with h5py.File(bare, "r+") as f:
        del f["observables/drag_force"]
    bare_prof = str(tmp_path / "bare.profiles.h5")
    out = analyze("profiles", bare, "-o", bare_prof)
    assert "no wall_stress_bottom/top or drag_force samples" in out.stderr
    r = analyze("balance", bare_prof, "-o", str(tmp_path / "bare"), check=False)
    assert r.returncode != 0 and "records no wall stresses over its window" in r.stderr
