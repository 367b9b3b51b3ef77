"""yade-pkg/examples/suspension.py end to end under the real yade binary: a tiny sheared run
writes an H5MD file with the same layout as a native densus run (docs/FILE_FORMAT.md) that
densus-analyze reads unchanged; the rods variant (clumps) runs; bad options exit with status 2
and a one-line error naming the option."""
import os
import subprocess

import h5py
import numpy as np
import pytest

import reference as ref

SCRIPT = os.path.join(ref.ROOT, "yade-pkg", "examples", "suspension.py")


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
    analyze = os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(ref.ROOT, "build")),
                           "analysis", "densus-analyze")
    assert os.path.exists(analyze), f"{analyze} not built"
    a = subprocess.run([analyze, "profiles", out, "-o", str(tmp_path / "p.h5")],
                       capture_output=True, text=True, timeout=120)
    assert a.returncode == 0, a.stdout + a.stderr


def test_rods_as_clumps_run(tmp_path):
    out = str(tmp_path / "r.h5")
    r = yade("rods=1", "aspect_ratio=2", "mu_p=0", "n=20", "phi=0.3", "strain=0.002",
             "snapshot_every=10", f"out={out}")
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert "(20 clumps)" in r.stdout


@pytest.mark.parametrize("arg,name", [("phi=0.9", "phi"), ("bogus=1", "bogus")])
def test_bad_option_exits_2(arg, name):
    r = yade(arg)
    assert r.returncode == 2, r.stdout[-2000:] + r.stderr[-2000:]
    err = [line for line in r.stderr.splitlines() if "suspension.py: error" in line]
    assert len(err) == 1 and name in err[0]
    assert "Traceback" not in r.stderr
