"""yade-pkg/examples/suspension.py end to end under the real yade binary: a tiny sheared run
writes an H5MD file with the same layout as a native densus run (docs/FILE_FORMAT.md) that
densus-analyze reads unchanged; the rods variant (clumps) writes the rods as a native rod run
does; a short run at the implicit step stays stable; bad options exit with status 2 and a
one-line error naming the option."""
import os
import subprocess

import h5py
import numpy as np
import pytest

import reference as ref

SCRIPT = os.path.join(ref.ROOT, "yade-pkg", "examples", "suspension.py")
ANALYZE = os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(ref.ROOT, "build")),
                       "analysis", "densus-analyze")


def yade(*args):
    return subprocess.run(["yade", "-n", "-j1", "-x", SCRIPT, *args], capture_output=True,
                          text=True, timeout=500)


def datasets(f):
    out = set()
    f.visititems(lambda name, obj: out.add(name) if isinstance(obj, h5py.Dataset) else None)
    return out


def test_shear_run_writes_densus_layout(tmp_path):
    out = str(tmp_path / "y.h5")
    r = yade("n=60", "phi=0.5", "strain=0.004", "snapshot_every=10", "observable_every=5",
             f"out={out}")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "wrote" in r.stdout
    # A native densus file of the same kind (densus' own script) for the layout.
    nat = str(tmp_path / "d.h5")
    r2 = subprocess.run(["/usr/bin/python3", os.path.join(ref.ROOT, "scripts", "shear.py"),
                         "--phi", "0.5", "--n", "60", "--strain", "0.004", "--no-log-term",
                         "--snapshot-every", "10", "--out", nat], capture_output=True,
                        text=True, timeout=300)
    assert r2.returncode == 0, r2.stdout[-2000:] + r2.stderr[-2000:]
    with h5py.File(out) as fy, h5py.File(nat) as fd:
        missing = {d for d in datasets(fd) if not d.startswith("particles/bodies")} - datasets(fy)
        assert not missing, f"datasets missing in the YADE file: {sorted(missing)}"
        P = fy["observables/pressure/value"][:]
        assert np.all(np.isfinite(P)) and len(P) >= 8
        x = fy["particles/all/position/value"][-1]
        L = fy["particles/all/box/edges"][:]
        assert np.all(x >= 0) and np.all(x < L)  # wrapped, as densus writes them
        assert fy["parameters"].attrs["flow"] in ("simple_shear", b"simple_shear")
    assert os.path.exists(ANALYZE), f"{ANALYZE} not built"
    a = subprocess.run([ANALYZE, "profiles", out, "-o", str(tmp_path / "p.h5")],
                       capture_output=True, text=True, timeout=120)
    assert a.returncode == 0, a.stdout + a.stderr


def _rotation(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def test_rods_as_clumps_run(tmp_path):
    """Rods (YADE clumps, implicit squeeze at the native step) are written as densus rods:
    /particles/bodies as a native rod run has it, each member at centre + Q d_m (minimum
    image), and densus-analyze profiles reads the rods by their centres (--particles bodies):
    the velocity profile is the imposed shear."""
    out = str(tmp_path / "r.h5")
    r = yade("rods=1", "aspect_ratio=2", "mu_p=0", "n=20", "phi=0.3", "strain=0.002",
             "snapshot_every=10", f"out={out}")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "(20 clumps)" in r.stdout
    nat = str(tmp_path / "rn.h5")
    r2 = subprocess.run(["/usr/bin/python3", os.path.join(ref.ROOT, "scripts", "shear.py"),
                         "--rods", "--aspect-ratio", "2", "--mu-p", "0", "--n", "20", "--phi",
                         "0.3", "--strain", "0.002", "--snapshot-every", "10", "--out", nat],
                        capture_output=True, text=True, timeout=300)
    assert r2.returncode == 0, r2.stdout[-2000:] + r2.stderr[-2000:]
    with h5py.File(out) as f, h5py.File(nat) as fd:
        want = {d for d in datasets(fd) if d.startswith("particles/bodies")}
        assert want and not want - datasets(f), sorted(want - datasets(f))
        b = f["particles/bodies"]
        L = f["particles/all/box/edges"][:]
        assert b["position/value"].shape[0] == f["particles/all/position/value"].shape[0]
        for t in (0, -1):
            X, q = b["position/value"][t], b["orientation/value"][t]
            x = f["particles/all/position/value"][t]
            off = f["particles/all/box/lees_edwards_offset/value"][t]
            for k, (first, count) in enumerate(zip(b["first_member"][:], b["member_count"][:])):
                for m in range(first, first + count):
                    d = x[m] - X[k]
                    ky = np.round(d[1] / L[1])
                    d[1] -= ky * L[1]
                    d[0] -= ky * off
                    d[[0, 2]] -= L[[0, 2]] * np.round(d[[0, 2]] / L[[0, 2]])
                    err = np.abs(d - _rotation(q[k]) @ b["member_offset"][m]).max()
                    assert err < 1e-9, (t, k, m, err)
    p = str(tmp_path / "rp.h5")
    a = subprocess.run([ANALYZE, "profiles", out, "-o", p, "--particles", "bodies"],
                       capture_output=True, text=True, timeout=120)
    assert a.returncode == 0, a.stdout + a.stderr
    with h5py.File(p) as f:
        y, ux = f["profiles/y"][:], f["profiles/ux"][:]
    ok = np.isfinite(ux)
    slope = np.polyfit(y[ok], ux[ok], 1)[0]
    assert abs(slope - 0.01) < 0.25 * 0.01, slope


def test_implicit_step_run_is_stable(tmp_path):
    """phi 0.55 at native densus' implicit step (24x the explicit one): bounded velocities,
    a pressure of the order of the native one (0.1-0.3 over strain 0.1-0.2)."""
    out = str(tmp_path / "s.h5")
    r = yade("n=100", "phi=0.55", "strain=0.2", f"out={out}")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "dt 0.0048" in r.stdout, r.stdout[-2000:]
    with h5py.File(out) as f:
        assert "implicit squeeze" in str(f["parameters"].attrs["integrator"])
        v = f["particles/all/velocity/value"][:]
        assert np.all(np.isfinite(v)) and np.abs(v).max() < 0.5
        strain = f["observables/strain/value"][:]
        P = f["observables/pressure/value"][:][strain >= 0.1]
    assert 0.02 < np.mean(P) < 1.0, np.mean(P)


@pytest.mark.parametrize("arg,name", [("phi=0.9", "phi"), ("bogus=1", "bogus"),
                                      ("squeeze=semi", "squeeze")])
def test_bad_option_exits_2(arg, name):
    r = yade(arg)
    assert r.returncode == 2, r.stdout[-2000:] + r.stderr[-2000:]
    err = [line for line in r.stderr.splitlines() if "suspension.py: error" in line]
    assert len(err) == 1 and name in err[0]
    assert "Traceback" not in r.stderr
