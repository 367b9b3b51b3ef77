"""Run files while and after they are written: live reading (SWMR) by h5py and
densus-analyze from another process, chunk shapes, compression, the XDMF sidecar, and the
scripts' small things (interpreter, unbuilt checkout, summaries)."""
import os
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ET

import h5py
import numpy as np
import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
SHEAR = os.path.join(ROOT, "scripts", "shear.py")
KOL = os.path.join(ROOT, "scripts", "kolmogorov.py")
BUILD = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))
ANALYZE = os.path.join(BUILD, "analysis", "densus-analyze")


def test_live_run_is_readable_while_running(tmp_path):
    """A second process reads every complete sample of a running run (h5py with swmr=True
    and densus-analyze profiles), several times while it grows."""
    out = str(tmp_path / "live.h5")
    proc = subprocess.Popen([sys.executable, SHEAR, "--n", "100", "--phi", "0.5", "--strain",
                             "3", "--shear-rate", "0.05", "--snapshot-every", "200",
                             "--quiet", "--threads", "1", "--out", out],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        seen = []
        deadline = time.time() + 240
        while len(seen) < 3 and time.time() < deadline and proc.poll() is None:
            time.sleep(0.5)
            if not os.path.exists(out):
                continue
            with h5py.File(out, "r", swmr=True) as f:  # never a half-built, locked file
                if f.attrs.get("run_status") != "running":
                    continue
                pos = f["particles/all/position"]
                n = min(len(pos["step"]), len(pos["value"]))
                if n < 2:
                    continue
                steps = pos["step"][:n]
                assert np.all(np.diff(steps) == 200)
                assert np.all(np.isfinite(pos["value"][:n]))
            r = subprocess.run([ANALYZE, "profiles", out, "-o", str(tmp_path / "p.h5"),
                                "--t-start", "0"], capture_output=True, text=True)
            assert r.returncode == 0, r.stderr
            if proc.poll() is None:
                seen.append(n)
        assert proc.poll() is None or len(seen) >= 1, "the run finished before it was read"
        assert len(seen) >= 1 and seen == sorted(seen)
    finally:
        proc.wait(timeout=600)
    assert proc.returncode == 0, proc.stderr.read()
    with h5py.File(out, "r") as f:  # closed cleanly: plain read-only open works again
        assert f.attrs["run_status"] == "complete"


def test_chunks_compression_and_sidecar(tmp_path):
    plain, packed = str(tmp_path / "plain.h5"), str(tmp_path / "packed.h5")
    args = ["--n", "100", "--phi", "0.5", "--strain", "0.02", "--snapshot-every", "100",
            "--quiet", "--threads", "1"]
    for out, extra in ((plain, []), (packed, ["--compress"])):
        subprocess.run([sys.executable, SHEAR, *args, *extra, "--out", out], check=True,
                       capture_output=True)
    with h5py.File(plain, "r") as a, h5py.File(packed, "r") as b:
        for name in ["position", "velocity", "image", "stress", "stress_contact"]:
            va, vb = a[f"particles/all/{name}/value"], b[f"particles/all/{name}/value"]
            assert va.chunks[0] <= 4 and va.chunks[1:] == va.shape[1:]
            assert va.compression is None and vb.compression == "gzip" and vb.shuffle
            np.testing.assert_array_equal(va[...], vb[...])  # lossless
        assert a["observables/mu/value"].chunks == (256,)
    assert os.path.getsize(packed) < os.path.getsize(plain)
    # Sidecar: valid XML whose every HDF reference exists in the run with the stated shape.
    for run in (plain, packed):
        xdmf = run[:-3] + ".xdmf"
        root = ET.parse(xdmf).getroot()
        refs = 0
        with h5py.File(run, "r") as f:
            frames = len(f["particles/all/position/step"])
            grids = root.findall(".//Grid[@Name='particles']/Grid")
            assert len(grids) == frames
            names = {a.get("Name") for a in grids[0].findall("Attribute")}
            assert {"radius", "velocity", "angular_velocity", "stress", "species"} <= names
            for item in root.iter("DataItem"):
                if item.get("Format") != "HDF":
                    continue
                fname, path = item.text.strip().split(":", 1)
                assert fname == os.path.basename(run)
                dims = tuple(int(d) for d in item.get("Dimensions").split())
                assert path in f and f[path].shape == dims, (path, dims)
                assert int(item.get("Precision")) == f[path].dtype.itemsize
                refs += 1
            for slab in root.iter("DataItem"):
                if slab.get("ItemType") != "HyperSlab":
                    continue
                sel, data = list(slab)
                start, _, count = np.array(sel.text.split(), int).reshape(3, -1)
                shape = tuple(int(d) for d in data.get("Dimensions").split())
                assert np.all(start + count <= np.array(shape))
                assert np.prod(count) == np.prod([int(d) for d in slab.get("Dimensions").split()])
        assert refs > 5 * frames


def test_direct_execution_with_another_python_first_on_path(tmp_path):
    """`scripts/shear.py` through its #!/usr/bin/env python3 with a python3 first on PATH
    that cannot import numpy: the script re-executes with the module's interpreter."""
    fake = tmp_path / "bin"
    fake.mkdir()
    (fake / "python3").write_text("#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n")
    (fake / "python3").chmod(0o755)
    env = dict(os.environ, PATH=f"{fake}:{os.environ['PATH']}")
    env.pop("PYTHONPATH", None)
    r = subprocess.run([SHEAR, "--n", "30", "--phi", "0.3", "--strain", "0.001", "--quiet",
                        "--out", str(tmp_path / "d.h5")], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    assert "mu" in r.stdout


def test_unbuilt_checkout_says_what_to_do(tmp_path):
    checkout = tmp_path / "checkout"
    shutil.copytree(os.path.join(ROOT, "scripts"), checkout / "scripts")
    env = dict(os.environ)
    for k in ("DENSUS_BUILD", "DENSUS_PYTHONPATH", "PYTHONPATH"):
        env.pop(k, None)
    for script in ("shear.py", "kolmogorov.py"):
        r = subprocess.run([sys.executable, str(checkout / "scripts" / script), "--help"],
                           capture_output=True, text=True, env=env)
        assert r.returncode == 2
        assert "Traceback" not in r.stderr
        assert "densus is not built: run `bash tools/setup.sh`" in r.stderr


def test_summary_of_inhomogeneous_run_has_no_box_mu(tmp_path):
    out = str(tmp_path / "kol.h5")
    r = subprocess.run([sys.executable, KOL, "--phi", "0.3", "--kappa", "0.05", "--box", "8",
                        "16", "8", "--strain", "0.01", "--snapshot-every", "100", "--quiet",
                        "--out", out], capture_output=True, text=True, check=True)
    lines = r.stdout.splitlines()
    assert any(ln.split()[0] == "pressure" for ln in lines[1:] if ln.split())
    assert any("contact_number" in ln for ln in lines)
    assert not any(ln.split() and ln.split()[0] in ("mu", "shear_stress", "viscous_number")
                   for ln in lines[1:])
    assert "densus-analyze profiles" in r.stdout
