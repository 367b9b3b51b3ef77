"""scripts/shear.py end to end: H5MD layout, stored parameters, resume after interruption."""
import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "shear.py")


def run_script(*args, check=True):
    env = dict(os.environ)
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          env=env, check=check)


def test_writes_h5md_layout(tmp_path):
    out = str(tmp_path / "run.h5")
    r = run_script("--n", "200", "--phi", "0.5", "--strain", "0.01", "--snapshot-every", "250",
                   "--observable-every", "50", "--out", out)
    assert "mu" in r.stdout
    with h5py.File(out, "r") as f:
        assert list(f["h5md"].attrs["version"]) == [1, 1]
        assert f["h5md/creator"].attrs["name"] == "densus"
        par = f["parameters"].attrs
        for key in ["phi", "mu_p", "shear_rate", "seed", "dt", "k_n", "h_c", "log_term", "flow"]:
            assert key in par, key
        assert par["flow"] == "simple_shear"
        n_steps = int(par["total_steps"])
        all_ = f["particles/all"]
        pos = all_["position/value"]
        assert pos.shape[1:] == (200, 3)
        assert all_["stress/value"].shape[1:] == (200, 3, 3)
        steps = all_["position/step"][...]
        assert steps[0] == 0 and steps[-1] == n_steps  # ends at the full strain
        # every 250 steps, and the last step (the run length is set by --strain alone)
        assert np.all(np.diff(steps[:-1]) == 250) and 0 < steps[-1] - steps[-2] <= 250
        assert np.all((pos[...] >= 0) & (pos[...] < f["particles/all/box/edges"][...]))
        obs = f["observables"]
        for name in ["stress", "stress_contact", "stress_lubrication", "pressure", "mu",
                     "viscous_number", "contact_number", "max_stokes_number"]:
            assert len(obs[name + "/value"]) == len(obs[name + "/step"])
        # Bulk stress = sum of per-particle stresses / V, on snapshot steps.
        V = np.prod(f["particles/all/box/edges"][...])
        s_bulk = obs["stress/value"][list(obs["stress/step"][...]).index(steps[-1])]
        s_part = all_["stress/value"][-1].sum(axis=0) / V
        np.testing.assert_allclose(s_part, s_bulk, rtol=1e-9, atol=1e-12)
        # Parts add up.
        np.testing.assert_allclose(obs["stress_contact/value"][...] + obs["stress_lubrication/value"][...],
                                   obs["stress/value"][...], rtol=1e-12, atol=1e-14)


def test_resume_after_kill_matches_uninterrupted(tmp_path):
    # 15000 steps: the run must outlast its first checkpoint (step 2000) by more than this
    # process's polling and sleep, also while ctest -j keeps the CPUs busy. At 5000 steps the
    # rest took 0.2 s; pytest_densus failed once under ctest -j2 without repeating, and this
    # test's margin was the thinnest of the timed ones.
    common = ["--n", "150", "--phi", "0.52", "--strain", "0.6", "--snapshot-every", "1000",
              "--checkpoint-every", "2000", "--quiet"]
    ref = str(tmp_path / "ref.h5")
    run_script(*common, "--out", ref)
    # Kill -9 a run at a random moment after its first checkpoint, then resume it.
    cut = str(tmp_path / "cut.h5")
    proc = subprocess.Popen([sys.executable, SCRIPT, *common, "--out", cut])
    deadline = time.time() + 120
    while not os.path.exists(cut + ".checkpoint.h5") and time.time() < deadline:
        time.sleep(0.01)
    time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL, "the run finished before it could be killed"
    run_script(*common, "--out", cut, "--resume")
    with h5py.File(ref, "r") as a, h5py.File(cut, "r") as b:
        # the in-run profile sums too (on by default): the resumed file keeps them exactly
        for name in ["particles/all/position", "particles/all/velocity", "observables/mu",
                     "observables/profile_sums/spheres/bins",
                     "observables/profile_sums/spheres/box",
                     "observables/profile_sums/migration_amplitude"]:
            np.testing.assert_array_equal(a[name + "/step"][...], b[name + "/step"][...])
            np.testing.assert_allclose(a[name + "/value"][...], b[name + "/value"][...],
                                       rtol=1e-9, atol=1e-9)


def test_sorted_run_writes_the_same_file_in_id_order(tmp_path):
    # One run never sorted, one scrambled in memory at the start and sorted every 30 steps.
    # Explicit integrator: sorting changes only the summation order, so the files agree to
    # rounding (the implicit passes would differ at their tolerance).
    from densus import scenes
    files = {}
    for name, sort_every in (("plain", 0), ("sorted", 30)):
        scene, pairs, params = scenes.shear_scene(phi=0.55, mu_p=0.2, shear_rate=0.01, n=150,
                                                  seed=2, integrator="explicit",
                                                  sort_every=sort_every)
        if sort_every:
            scene.reorder(np.random.default_rng(4).permutation(150).tolist())
        files[name] = str(tmp_path / f"{name}.h5")
        scenes.run(scene, pairs, params, files[name], 0.01, 1000, quiet=True)
        assert np.array_equal(scene.particles.id, np.arange(150)) == (sort_every == 0)
    with h5py.File(files["plain"], "r") as a, h5py.File(files["sorted"], "r") as b:
        assert a["parameters"].attrs["sort_every"] == 0 and b["parameters"].attrs["sort_every"] == 30
        for name in ["radius", "species", "mass"]:
            np.testing.assert_array_equal(a["particles/all/" + name][...], b["particles/all/" + name][...])
        for name in ["position", "velocity", "angular_velocity", "stress", "image"]:
            va, vb = a[f"particles/all/{name}/value"][...], b[f"particles/all/{name}/value"][...]
            np.testing.assert_allclose(va, vb, rtol=1e-9, atol=1e-9 * np.abs(va).max(), err_msg=name)
    r = run_script("--sort-every", "-1", "--out", str(tmp_path / "x.h5"), check=False)
    assert r.returncode == 2 and "--sort-every = -1" in r.stderr


def test_bad_input_exits_with_message(tmp_path):
    r = run_script("--phi", "0.75", "--out", str(tmp_path / "x.h5"), check=False)
    assert r.returncode == 2
    assert "phi = 0.75" in r.stderr
    r = run_script("--mu-p", "-1", "--out", str(tmp_path / "x.h5"), check=False)
    assert r.returncode == 2 and "mu_p" in r.stderr
    r = run_script("--strain", "0", "--n", "100", "--out", str(tmp_path / "x.h5"), check=False)
    assert r.returncode == 2 and "strain" in r.stderr


def test_kolmogorov_script_spheres_and_rods(tmp_path):
    kol = os.path.join(ROOT, "scripts", "kolmogorov.py")
    for extra in ([], ["--rods", "--aspect-ratio", "1.5"]):
        out = str(tmp_path / ("rods.h5" if extra else "spheres.h5"))
        r = subprocess.run([sys.executable, kol, "--phi", "0.3", "--kappa", "0.05", "--box", "10", "20", "10",
                            "--strain", "0.01", "--snapshot-every", "100", "--quiet", "--out", out, *extra],
                           capture_output=True, text=True, check=True)
        assert "mu" in r.stdout
        with h5py.File(out, "r") as f:
            assert f["parameters"].attrs["flow"] == "sinusoidal"
            assert f["parameters"].attrs["kappa"] == 0.05
            assert ("bodies" in f["particles"]) == bool(extra)
    r = subprocess.run([sys.executable, kol, "--kappa", "-1", "--out", str(tmp_path / "x.h5")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "kappa" in r.stderr


@pytest.mark.parametrize("option", ["--snapshot-every", "--observable-every",
                                    "--checkpoint-every"])
def test_output_interval_longer_than_the_run(tmp_path, option):
    # An interval beyond the run changes nothing in its length (steps from --strain alone),
    # writes the first and last step only, and is said in the start line.
    out = str(tmp_path / "long.h5")
    base = ["--n", "60", "--phi", "0.45", "--strain", "0.03", "--shear-rate", "0.05",
            "--no-log-term", "--threads", "1"]
    ref = str(tmp_path / "ref.h5")
    run_script(*base, "--out", ref)
    r = run_script(*base, option, "1000000000", "--out", out)
    with h5py.File(ref, "r") as f:
        dt = float(f["parameters"].attrs["dt"])
        ref_steps = int(f["parameters"].attrs["total_steps"])
        ref_x = f["particles/all/position/value"][-1]
    expected = int(np.ceil(0.03 / (0.05 * dt)))
    assert ref_steps == expected
    assert f"{expected} steps" in r.stderr
    what = option[2:].split("-")[0]
    assert "output:" in r.stderr
    line = next(ln for ln in r.stderr.splitlines() if ln.startswith("output:"))
    if what == "checkpoint":
        assert "a checkpoint at the end only (every 1000000000" in line
    else:
        assert f"{what}s at the first and last step only (every 1000000000 > {expected}" in line
    with h5py.File(out, "r") as f:
        par = f["parameters"].attrs
        assert int(par["total_steps"]) == expected
        snap = f["particles/all/position/step"][...]
        obs = f["observables/mu/step"][...]
        assert snap[-1] == expected and obs[-1] == expected  # the final state is written
        if what == "snapshot":
            assert list(snap) == [0, expected]
            assert len(obs) > 2  # observables keep their own default
        elif what == "observable":
            assert list(obs) == [0, expected]
            assert len(snap) > 2
        else:
            assert len(snap) > 2 and len(obs) > 2
        # The same trajectory as the run with default intervals; to rounding only, since a
        # snapshot step takes the pair loop that also sums per-particle stresses, whose
        # force sums are rounded in another order.
        np.testing.assert_allclose(f["particles/all/position/value"][-1], ref_x, rtol=0,
                                   atol=1e-10)
    assert os.path.exists(out + ".checkpoint.h5")


def test_ctrl_c_stops_between_steps_and_resumes(tmp_path):
    # Ctrl-C reaches a run through its progress operation (the engine runs with the GIL
    # released): it stops within a progress interval, keeps the file marked running, exits
    # with 130, and --resume then gives the uninterrupted run's file.
    common = ["--n", "150", "--phi", "0.52", "--strain", "0.6", "--snapshot-every", "1000",
              "--checkpoint-every", "2000", "--quiet"]
    ref = str(tmp_path / "ref.h5")
    run_script(*common, "--out", ref)
    cut = str(tmp_path / "cut.h5")
    proc = subprocess.Popen([sys.executable, SCRIPT, *common, "--out", cut],
                            stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while not os.path.exists(cut + ".checkpoint.h5") and time.time() < deadline:
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    t0 = time.time()
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert time.time() - t0 < 10, "the interrupt waited for the run"
    assert "interrupted at step" in err and "--resume" in err, err
    with h5py.File(cut, "r") as f:
        assert f.attrs["run_status"] == "running"
    run_script(*common, "--out", cut, "--resume")
    with h5py.File(ref, "r") as a, h5py.File(cut, "r") as b:
        assert b.attrs["run_status"] == "complete"
        for name in ["particles/all/position", "particles/all/velocity", "observables/mu"]:
            np.testing.assert_array_equal(a[name + "/step"][...], b[name + "/step"][...])
            np.testing.assert_allclose(a[name + "/value"][...], b[name + "/value"][...],
                                       rtol=1e-9, atol=1e-9)
