"""Rods from Python: packings, body arrays, shear.py --rods (H5MD bodies layout, resume)."""
import math
import os
import subprocess
import sys

import h5py
import numpy as np

import densus

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "shear.py")


def test_rod_shape_geometry():
    s = densus.RodShape(aspect_ratio=3)
    assert (s.n_s, s.spacing, s.length) == (5, 1.0, 6.0)
    # 5 spheres at spacing a: 4 pi/3 + 4 (4 pi/3 - 5 pi/12) = 5 pi (exact union volume).
    assert math.isclose(s.properties()["volume"], 5 * math.pi, rel_tol=1e-13)
    assert densus.RodShape(n_s=2, spacing=0.5).aspect_ratio == 1.25


def test_rod_packing_and_scene_views():
    pk = densus.rod_packing(phi=0.6, n_rods=60, aspect_ratio=1.5, seed=4)
    assert abs(pk.phi - 0.6) < 1e-12 and pk.min_gap >= 0.999e-3
    again = densus.rod_packing(phi=0.6, n_rods=60, aspect_ratio=1.5, seed=4)
    assert np.array_equal(pk.orientation, again.orientation)
    scene = densus.Scene(pk.box, densus.SimpleShear(0.01, pk.box.edges[1]))
    pk.add_to_scene(scene)
    b = scene.bodies
    assert len(b) == 60 and len(scene.particles) == 120
    assert list(scene.particles.body[:4]) == [0, 0, 1, 1]
    assert np.allclose(np.linalg.norm(b.orientation, axis=1), 1)
    assert math.isclose(b.volume.sum() / pk.box.volume, 0.6, rel_tol=1e-12)
    pairs = densus.PairForces(densus.Lubrication(), densus.HookeanContact())
    scene.forces = [pairs, densus.StokesDrag()]
    scene.integrator = densus.SplitIntegrator()  # (with the bodies' update)
    scene.choose_time_step()
    scene.run(200)
    # Members move rigidly with their body: u_m = V + W x (r_m - R).
    x, v = scene.particles.x, scene.particles.v
    for k in range(3):
        i = b.first[k]
        arm = x[i] - b.x[k]
        arm -= np.round(arm / pk.box.edges) * pk.box.edges  # no body sits across y here
        if abs(arm[1]) < 2:
            assert np.allclose(v[i], b.v[k] + np.cross(b.w[k], arm), atol=1e-12)


def run_script(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          env=dict(os.environ), check=True)


def test_shear_script_rods_layout_and_resume(tmp_path):
    full = str(tmp_path / "full.h5")
    common = ["--rods", "--aspect-ratio", "2", "--n", "60", "--phi", "0.45",
              "--snapshot-every", "20", "--observable-every", "10", "--checkpoint-every", "20",
              "--shear-rate", "0.05"]
    run_script(*common, "--strain", "0.02", "--out", full)
    with h5py.File(full, "r") as f:
        par = f["parameters"].attrs
        assert par["mu_p"] == 0.0 and par["n_s"] == 3 and par["n_bodies"] == 60
        assert "RigidBodyIntegrator" in list(par["engines"])
        body = f["particles/all/body"][...]
        assert body.shape == (180,) and body.max() == 59 and body.min() == 0
        bg = f["particles/bodies"]
        assert bg["orientation/value"].shape[1:] == (60, 4)
        q = bg["orientation/value"][-1]
        assert np.allclose(np.linalg.norm(q, axis=1), 1)
        assert bg["position/value"].shape[1:] == (60, 3)
        assert bg["stress/value"].shape[1:] == (60, 3, 3)
        # Body stress = sum of its members' stresses; bulk = sum / V.
        s_all = f["particles/all/stress/value"][-1]
        s_body = bg["stress/value"][-1]
        assert np.allclose(s_body, s_all.reshape(60, 3, 3, 3).sum(axis=1))
        # Member velocities in the file follow the bodies' full-step velocities.
        x = f["particles/all/position/value"][-1]
        u = f["particles/all/velocity/value"][-1]
        R = bg["position/value"][-1]
        V = bg["velocity/value"][-1]
        W = bg["angular_velocity/value"][-1]
        L = f["particles/all/box/edges"][...]
        for k in range(60):
            arm = x[3 * k + 1] - R[k]  # middle member sits at the centre of mass
            assert np.linalg.norm(arm - np.round(arm / L) * L) < 1e-9
            a0 = x[3 * k] - R[k]
            a0[[0, 2]] -= np.round(a0[[0, 2]] / L[[0, 2]]) * L[[0, 2]]
            if abs(a0[1]) < 2:  # not split by the sheared boundary
                assert np.allclose(u[3 * k], V[k] + np.cross(W[k], a0), atol=1e-10)
        final = f["particles/bodies/position/value"][-1]
        full_steps = f["particles/bodies/position/step"][...]
        sums = {k: (f[f"observables/profile_sums/{k}/step"][...],
                    f[f"observables/profile_sums/{k}/value"][...])
                for k in ("spheres/bins", "bodies/bins", "bodies/box")}
    # Interrupted at half the strain, then resumed: same end state.
    part = str(tmp_path / "part.h5")
    run_script(*common, "--strain", "0.01", "--out", part)
    run_script(*common, "--strain", "0.02", "--out", part, "--resume")
    with h5py.File(part, "r") as f:
        assert np.allclose(f["particles/bodies/position/value"][-1], final, atol=1e-12)
        steps = f["particles/bodies/position/step"][...]
        # every 20 steps and the last: the shorter first run's own last step is not kept
        np.testing.assert_array_equal(steps, full_steps)
        assert np.all(np.diff(steps[:-1]) == 20) and steps[-1] % 20 != 0
        # the in-run profile sums of both sets continue as the uninterrupted run's
        for k, (s_full, v_full) in sums.items():
            np.testing.assert_array_equal(f[f"observables/profile_sums/{k}/step"][...], s_full)
            np.testing.assert_allclose(f[f"observables/profile_sums/{k}/value"][...], v_full,
                                       rtol=1e-9, atol=1e-9, err_msg=k)
