"""In-run profile sums (/observables/profile_sums, engine/io/profile_sampler.hpp): a run that
writes snapshots and in-run sums at the same samples gives the same profiles and errors from
either (densus-analyze profiles --source), for the automatic (MSER) start and a window chosen
afterwards, for spheres and rods, and between walls (the wall particles in neither); the
in-run phi conserves the solid volume; options that contradict the sums are refused."""
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
KOLMOGOROV = os.path.join(ROOT, "scripts", "kolmogorov.py")
SHEAR = os.path.join(ROOT, "scripts", "shear.py")
BUILD = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))
ANALYZE = os.path.join(BUILD, "analysis", "densus-analyze")
# Sinusoidal flow in a box just large enough for the neighbour list; snapshots and sums at the
# same steps (and the last one).
COMMON = ["--box", "8", "16", "8", "--kappa", "0.02", "--snapshot-every", "40",
          "--profile-every", "40", "--observable-every", "10", "--quiet", "--threads", "1"]


def run_kolmogorov(out, *args):
    subprocess.run([sys.executable, KOLMOGOROV, *COMMON, *args, "--out", out], check=True,
                   capture_output=True, text=True)


def analyze(*args, check=True):
    return subprocess.run([ANALYZE, "profiles", *args], capture_output=True, text=True,
                          check=check)


def assert_same_profiles(a, b):
    """Every dataset and attribute of two profile files equal to rounding (errors: to the
    rounding of a variance, sqrt(eps) of the value), but for what was averaged."""
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        assert fa.attrs["frames_from"] == "snapshots" and fb.attrs["frames_from"] == "in-run sums"
        for k, va in fa.attrs.items():
            if k == "frames_from":
                continue
            vb = fb.attrs[k]
            if isinstance(va, (float, np.floating)):
                assert va == pytest.approx(vb, rel=1e-12, nan_ok=True), k
            else:
                assert np.array_equal(va, vb), k
        names, names_b = [], []
        fa.visititems(lambda n, o: names.append(n) if isinstance(o, h5py.Dataset) else None)
        fb.visititems(lambda n, o: names_b.append(n) if isinstance(o, h5py.Dataset) else None)
        assert names == names_b
        for n in names:
            x, y = fa[n][...], fb[n][...]
            assert x.shape == y.shape, n
            if x.dtype.kind != "f":
                assert np.array_equal(x, y), n
                continue
            assert np.array_equal(np.isfinite(x), np.isfinite(y)), n
            ok = np.isfinite(x)
            atol = 1e-12 * np.abs(x[ok]).max() if ok.any() else 0.0
            if n.endswith("_err") and n[:-4] in fa:
                # the error of a quantity that is constant over the frames is the rounding
                # of its variance: ~sqrt(eps) of the value
                v = fa[n[:-4]][...]
                atol = max(atol, 1e-7 * np.abs(v[np.isfinite(v)]).max())
            np.testing.assert_allclose(x[ok], y[ok], rtol=1e-10, atol=atol, err_msg=n)


def compare_paths(tmp_path, run, *options):
    files = []
    for source in ("snapshots", "sums"):
        out = str(tmp_path / f"{source}.profiles.h5")
        analyze(run, "-o", out, "--source", source, *options)
        files.append(out)
    assert_same_profiles(*files)
    return files


@pytest.fixture(scope="module")
def sphere_run(tmp_path_factory):
    out = str(tmp_path_factory.mktemp("sums") / "spheres.h5")
    run_kolmogorov(out, "--phi", "0.5", "--strain", "0.4")
    return out


def test_same_profiles_from_sums_and_snapshots(sphere_run, tmp_path):
    with h5py.File(sphere_run, "r") as f:
        g = f["observables/profile_sums"]
        assert g.attrs["nbins"] == 16 and g.attrs["delta"] == 0.1 and g.attrs["every"] == 40
        np.testing.assert_array_equal(g["spheres/bins/step"][...],
                                      f["particles/all/position/step"][...])
    # MSER's start (on P, mu and the migration amplitude of the samples)
    snap, _ = compare_paths(tmp_path, sphere_run, "--delta", "0.1")
    with h5py.File(snap, "r") as f:
        assert "migration amplitude" in f.attrs["t_start_method"]
    # a window chosen afterwards, and bins of two stored bins each, local pressure
    compare_paths(tmp_path, sphere_run, "--t-start", "5", "--bin-width", "2", "--pressure", "local")


def test_simple_shear_across_the_sheared_boundary(tmp_path):
    # Lees-Edwards images and the whole-box summary (J from the imposed rate)
    run = str(tmp_path / "shear.h5")
    subprocess.run([sys.executable, SHEAR, "--n", "150", "--phi", "0.5", "--strain", "0.3",
                    "--snapshot-every", "50", "--profile-every", "50", "--quiet", "--threads",
                    "1", "--out", run], check=True, capture_output=True)
    snap, _ = compare_paths(tmp_path, run)
    with h5py.File(snap, "r") as f:
        assert np.isfinite(f["summary"].attrs["J"])


def test_wall_run_leaves_the_wall_particles_out_of_both(tmp_path):
    # a channel between walls: the sampler and the snapshots' profiles leave the wall
    # particles out alike, and the walls' record (/walls) is the same from either
    run = str(tmp_path / "channel.h5")
    subprocess.run([sys.executable, KOLMOGOROV, "--walls", "channel", "--u-max", "0.02",
                    "--phi", "0.45", "--box", "8", "20", "8", "--strain", "0.3",
                    "--snapshot-every", "100", "--profile-every", "100", "--observable-every",
                    "20", "--quiet", "--threads", "1", "--out", run], check=True,
                   capture_output=True)
    snap, _ = compare_paths(tmp_path, run)
    compare_paths(tmp_path, run, "--t-start", "20", "--bin-width", "2")
    with h5py.File(run, "r") as r, h5py.File(snap, "r") as f:
        free = int((r["particles/all/wall"][...] == 0).sum())
        assert 0 < free < len(r["particles/all/wall"])
        np.testing.assert_allclose(f["profiles/n"][...].sum(), free, rtol=1e-12)
        y, w = f["profiles/y"][...], f.attrs["bin_width"]
        yb, yt = r["parameters"].attrs["y_bottom"], r["parameters"].attrs["y_top"]
        inside = (y + w / 2 <= yb) | (y - w / 2 >= yt)  # bins wholly in a wall layer
        assert inside.sum() >= 4
        np.testing.assert_array_equal(f["profiles/n"][...][inside], 0.0)
        assert f["walls"].attrs["n_samples"] > 0


def test_in_run_phi_conserves_the_solid_volume(sphere_run):
    with h5py.File(sphere_run, "r") as f:
        g = f["observables/profile_sums"]
        bins = g["spheres/bins/value"][...]
        box = g["spheres/box/value"][...]
        r = f["particles/all/radius"][...]
        L = f["particles/all/box/edges"][...]
    phi = (4 / 3 * np.pi * r ** 3).sum() / L.prod()
    # by centre and by exact overlap, the mean over the bins is the box phi in every sample
    np.testing.assert_allclose(bins[:, :, 1].mean(axis=1), phi, rtol=1e-12)
    np.testing.assert_allclose(bins[:, :, 2].mean(axis=1), phi, rtol=1e-12)
    np.testing.assert_allclose(box[:, 0], phi, rtol=1e-12)
    assert np.all(bins[:, :, 0].sum(axis=1) == len(r))


def test_rods_bodies_and_members(tmp_path):
    run = str(tmp_path / "rods.h5")
    run_kolmogorov(run, "--rods", "--phi", "0.4", "--strain", "0.2")
    with h5py.File(run, "r") as f:
        assert list(f["observables/profile_sums"].attrs["particle_sets"]) == ["spheres", "bodies"]
    for mode in ("bodies", "members"):
        compare_paths(tmp_path, run, "--particles", mode, "--t-start", "2")


def test_sparse_snapshots_and_refused_options(tmp_path):
    # snapshots at the first and last step only: the profiles come from the sums
    run = str(tmp_path / "sparse.h5")
    run_kolmogorov(run, "--phi", "0.5", "--strain", "0.2", "--snapshot-every", "1000000")
    out = str(tmp_path / "p.h5")
    analyze(run, "-o", out, "--delta", "0.1")
    with h5py.File(out, "r") as f:
        assert f.attrs["frames_from"] == "in-run sums" and f.attrs["n_snapshots_in_file"] == 2
        assert f.attrs["n_frames"] > 2
    r = analyze(run, "-o", out, "--delta", "0.3", check=False)
    assert r.returncode != 0 and "--delta 0.3 contradicts the in-run sums" in r.stderr
    assert "delta 0.1" in r.stderr
    r = analyze(run, "-o", out, "--delta", "-1", check=False)  # the range first
    assert r.returncode != 0 and "delta = -1 is out of range" in r.stderr
    r = analyze(run, "-o", out, "--bin-width", "3", check=False)
    assert r.returncode != 0 and "the in-run sums have 16 bins" in r.stderr
    # the snapshots can still be binned any way
    analyze(run, "-o", out, "--bin-width", "3", "--source", "snapshots")
    plain = str(tmp_path / "plain.h5")
    run_kolmogorov(plain, "--phi", "0.5", "--strain", "0.05", "--profile-every", "0")
    with h5py.File(plain, "r") as f:
        assert "profile_sums" not in f["observables"]
    r = analyze(plain, "-o", out, "--source", "sums", check=False)
    assert r.returncode != 0 and "has no /observables/profile_sums" in r.stderr


def test_options_the_sums_cannot_give_come_from_the_snapshots(tmp_path):
    # automatic source, sums denser than the snapshots but snapshots enough for a window:
    # another --delta, or a bin width that does not merge the sums' bins, is taken from the
    # snapshots (the same profiles as --source snapshots), and the notes say so
    run = str(tmp_path / "half.h5")
    run_kolmogorov(run, "--phi", "0.5", "--strain", "0.4", "--snapshot-every", "80")
    out, snap = str(tmp_path / "p.h5"), str(tmp_path / "snap.h5")
    analyze(run, "-o", out)
    with h5py.File(out, "r") as f:
        assert f.attrs["frames_from"] == "in-run sums"
    for option, value in (("--delta", "0.3"), ("--bin-width", "3")):
        r = analyze(run, "-o", out, option, value)
        assert "profiles from the snapshots, not the in-run sums: " + option in r.stderr
        analyze(run, "-o", snap, option, value, "--source", "snapshots")
        with h5py.File(out, "r") as fa, h5py.File(snap, "r") as fb:
            assert fa.attrs["frames_from"] == "snapshots"
            for name in ("phi", "ux", "mu", "J"):
                np.testing.assert_array_equal(fa["profiles"][name][...], fb["profiles"][name][...])


def test_float32_compressed_snapshots(tmp_path):
    run = str(tmp_path / "f32.h5")
    run_kolmogorov(run, "--phi", "0.5", "--strain", "0.2", "--precision", "float32",
                   "--compress")
    with h5py.File(run, "r") as f:
        assert f["parameters"].attrs["precision"] == "float32"
        for name in ("position", "velocity", "angular_velocity", "stress", "stress_contact"):
            v = f[f"particles/all/{name}/value"]
            assert v.dtype == np.float32 and v.compression == "gzip", name
        assert f["particles/all/image/value"].dtype == np.int32
        assert f["observables/profile_sums/spheres/bins/value"].dtype == np.float64
    # the snapshots' profiles (float32 input) against the sums' (float64 state): ~7 digits
    a, b = (str(tmp_path / f"{s}.h5") for s in ("snapshots", "sums"))
    analyze(run, "-o", a, "--source", "snapshots", "--t-start", "2")
    analyze(run, "-o", b, "--source", "sums", "--t-start", "2")
    with h5py.File(a, "r") as fa, h5py.File(b, "r") as fb:
        for q in ("n", "phi", "phi_overlap", "ux", "P_local", "mu"):
            x, y = fa["profiles/" + q][...], fb["profiles/" + q][...]
            np.testing.assert_allclose(x, y, rtol=1e-4, atol=1e-5 * np.nanmax(np.abs(x)), err_msg=q)
