"""Pressure-imposed shear from the script: what the run file records, and a resume that
continues the run while the box height changes (to rounding: the restored neighbour list is
built at the restart, so its pairs are summed in another order; the engine test
PressureControl.CheckpointRestoreContinuesBitwise checks the state itself bit for bit)."""
import math
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "shear.py")
COMMON = ["--n", "150", "--phi", "0.52", "--pressure", "1", "--viscous-number", "0.02",
          "--barostat-strain", "0.5", "--snapshot-every", "500", "--quiet", "--threads", "1"]


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          check=True)


def test_run_file_records_the_box_and_phi(tmp_path):
    out = str(tmp_path / "p.h5")
    proc = run_script(*COMMON, "--strain", "0.4", "--out", out)
    assert "volume_fraction" in proc.stdout  # the summary reports the phi reached
    with h5py.File(out, "r") as f:
        prm = f["parameters"].attrs
        assert prm["pressure_control"] and prm["pressure_target"] == 1.0
        assert prm["pressure_measure"] == "normal_stress"
        assert math.isclose(prm["shear_rate"], 0.02)  # J P / eta
        assert math.isclose(prm["viscous_number_target"], 0.02)
        assert math.isclose(prm["barostat_stiffness"], 2 * (1 + 0.02 ** 0.5) / 0.02 ** 0.5)
        obs = f["observables"]
        ly = obs["box_height/value"][...]
        phi = obs["volume_fraction/value"][...]
        assert np.ptp(ly) > 1e-3 * ly[0]  # the box moved
        edges = f["particles/all/box/edges"]  # an H5MD time-dependent element
        assert edges["value"].shape[1] == 3
        assert edges["value"].shape[0] == f["particles/all/position/value"].shape[0]
        lx, lz = edges["value"][0, 0], edges["value"][0, 2]
        radius = f["particles/all/radius"][...]
        solid = np.sum(4 / 3 * np.pi * radius ** 3)
        np.testing.assert_allclose(phi, solid / (lx * ly * lz), rtol=1e-12)
        # Positions lie in the box of their own snapshot.
        y = f["particles/all/position/value"][:, :, 1]
        assert np.all(y < edges["value"][:, 1][:, None]) and np.all(y >= 0)


def test_resume_continues_the_run(tmp_path):
    ref = str(tmp_path / "ref.h5")
    run_script(*COMMON, "--strain", "0.4", "--checkpoint-every", "1000", "--out", ref)
    cut = str(tmp_path / "cut.h5")
    run_script(*COMMON, "--strain", "0.2", "--checkpoint-every", "1000", "--out", cut)
    run_script(*COMMON, "--strain", "0.4", "--checkpoint-every", "1000", "--out", cut,
               "--resume")
    with h5py.File(ref, "r") as a, h5py.File(cut, "r") as b:
        for name in ["particles/all/position", "particles/all/box/edges",
                     "observables/box_height", "observables/pressure"]:
            np.testing.assert_array_equal(a[name + "/step"][...], b[name + "/step"][...])
            np.testing.assert_allclose(a[name + "/value"][...], b[name + "/value"][...],
                                       rtol=1e-9, atol=1e-9)


def test_profiles_of_a_pressure_imposed_run(tmp_path):
    """densus-analyze maps each snapshot onto the window's mean box height: the box phi is the
    mean of the snapshots' phi, with an error, and the state point carries it."""
    out = str(tmp_path / "p.h5")
    run_script(*COMMON, "--strain", "0.6", "--out", out)
    analyze = os.path.join(os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build")),
                           "analysis", "densus-analyze")
    prof = str(tmp_path / "prof.h5")
    proc = subprocess.run([analyze, "profiles", out, "-o", prof, "--t-start", "10"],
                          capture_output=True, text=True, check=True)
    assert "pressure-imposed run" in proc.stderr  # the note says how the box was treated
    with h5py.File(out, "r") as f, h5py.File(prof, "r") as g:
        edges = f["particles/all/box/edges"]
        t = edges["time"][...]
        ly = edges["value"][:, 1]
        lx, lz = edges["value"][0, 0], edges["value"][0, 2]
        solid = np.sum(4 / 3 * np.pi * f["particles/all/radius"][...] ** 3)
        phi = solid / (lx * ly * lz)
        window = t >= 10
        s = g["summary"].attrs
        np.testing.assert_allclose(s["phi"], np.mean(phi[window]), rtol=1e-10)
        assert 0 < s["phi_err"] < 0.01
        np.testing.assert_allclose(g["profiles/phi"][...].mean(), s["phi"], rtol=1e-10)


def test_blowup_check_expects_the_velocities_of_an_imposed_stress():
    """Near jamming velocity fluctuations grow as gammadot a J^(-1/2): under an imposed P the
    Stokes-number check scales with sqrt(gammadot P / eta), not gammadot alone."""
    import pytest
    import densus
    from densus import scenes
    def scene_with_slip(slip):
        scene, pairs, _ = scenes.shear_scene(phi=0.4, mu_p=0.2, n=40, seed=2, log_term=False,
                                             pressure=10.0, shear_rate=1e-3)
        scene.add_operation(densus.SanityCheck(pairs))
        scene.run(5)
        y = scene.particles.x[3, 1]
        scene.particles.v[3] = [scene.flow.ux(y) + slip, 0.0, 0.0]
        scene.run(1)
    scene_with_slip(0.5)  # 500 gammadot a, but J^(-1/2) = 100: expected near jamming
    with pytest.raises(densus.BlowUpError, match="Stokes number"):
        scene_with_slip(50.0)  # 100 x sqrt(gammadot P / eta) = 10 exceeded
