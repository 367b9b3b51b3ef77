"""Blow-ups are caught within the step they happen (densus.SanityCheck): each case forced."""
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

import densus
from densus import scenes

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def small_scene(n=40):
    scene, pairs, _ = scenes.shear_scene(phi=0.4, mu_p=0.2, shear_rate=0.01, n=n, seed=2,
                                         log_term=False)
    scene.add_operation(densus.SanityCheck(pairs))
    scene.run(5)  # fine as built
    return scene, pairs


def test_non_finite_velocity_is_caught_in_its_step():
    scene, _ = small_scene()
    step = scene.step
    scene.particles.v[7] = [np.nan, 0.0, 0.0]
    with pytest.raises(densus.BlowUpError, match=rf"blow-up at step {step} .*non-finite"):
        scene.run(1)


def test_overlap_beyond_a_tenth_of_a_prime_names_the_pair():
    box = densus.Box(10.0, 10.0, 10.0)
    scene = densus.Scene(box, densus.SimpleShear(0.01, 10.0))
    scene.particles.add([5.0, 5.0, 5.0], 1.0, 1.0, 0)
    scene.particles.add([5.0 + 2.0 - 0.15, 5.0, 5.0], 1.4, 1.0, 1)  # 0.15 a' with a' = 1
    scene.particles.add([1.0, 1.0, 1.0], 1.0, 1.0, 0)
    pairs = densus.PairForces(densus.Lubrication(log_term=False), densus.HookeanContact(mu_p=0.2))
    scene.forces = [pairs, densus.StokesDrag()]
    scene.add_operation(densus.SanityCheck(pairs))
    scene.integrator = densus.SplitIntegrator()
    scene.choose_time_step()
    # 2 + 1.4 - 1.85 = 0.55 overlap: far beyond 0.1 a'
    with pytest.raises(densus.BlowUpError, match=r"step 0 .*pair \(0, 1\) overlaps by 0\.55 a'"):
        scene.run(1)
    # just below the limit: runs
    scene2 = densus.Scene(box, densus.SimpleShear(0.01, 10.0))
    scene2.particles.add([5.0, 5.0, 5.0], 1.0, 1.0, 0)
    scene2.particles.add([5.0 + 2.4 - 0.09, 5.0, 5.0], 1.4, 1.0, 1)
    p2 = densus.PairForces(densus.Lubrication(log_term=False), densus.HookeanContact(mu_p=0.2))
    scene2.forces = [p2]
    scene2.add_operation(densus.SanityCheck(p2))
    scene2.integrator = densus.SplitIntegrator()
    scene2.choose_time_step()
    scene2.run(1)


def test_stokes_number_far_above_the_chosen_one():
    scene, _ = small_scene()
    # The scene sorted its particles at step 0: particle id 11 is found by its id, and the
    # message names the id.
    k = int(np.flatnonzero(scene.particles.id == 11)[0])
    y = scene.particles.x[k, 1]
    scene.particles.v[k] = [scene.flow.ux(y) + 5.0, 0.0, 0.0]  # slip 5 = 500 gammadot a
    with pytest.raises(densus.BlowUpError, match=r"particle 11 has Stokes number .* x the run's St"):
        scene.run(1)


def test_script_with_unstable_time_step_stops_with_diagnostics(tmp_path):
    out = str(tmp_path / "bad.h5")
    r = subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "shear.py"), "--n", "60",
                        "--phi", "0.55", "--strain", "0.5", "--integrator", "explicit", "--dt", "0.004",
                        "--snapshot-every",
                        "20", "--checkpoint-every", "20", "--quiet", "--out", out],
                       capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr
    line = r.stderr.strip().splitlines()[-1]
    assert "blow-up at step" in line and "likely cause" in line and "dt = 0.004" in line
    assert os.path.exists(out + ".blowup.h5")
    with h5py.File(out + ".blowup.h5", "r") as f:
        bad_step = int(f["checkpoint"].attrs["step"])
    assert f"blow-up at step {bad_step} " in line
    if os.path.exists(out + ".checkpoint.h5"):
        assert "last good checkpoint" in line
        with h5py.File(out + ".checkpoint.h5", "r") as f:
            good = f["checkpoint"]
            assert int(good.attrs["step"]) <= bad_step
            assert np.all(np.isfinite(good["position"][...]))
    with h5py.File(out, "r", swmr=True) as f:
        assert f.attrs["run_status"] != "complete"
        steps = f["particles/all/position/step"][...]
        assert len(steps) == 0 or steps[-1] < bad_step
