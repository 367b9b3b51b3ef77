"""Wall-bounded flows (docs/walls.md): the scenes, their run files, the momentum balance of a
steady channel run against the measured wall stresses, a bitwise resume with moving walls,
and rods between walls."""
import math
import os
import signal
import subprocess
import sys

import h5py
import numpy as np
import pytest

from densus import scenes

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
SCRIPT = os.path.join(ROOT, "scripts", "kolmogorov.py")
BUILD = os.environ.get("DENSUS_BUILD", os.path.join(ROOT, "build"))
ANALYZE = os.path.join(BUILD, "analysis", "densus-analyze")
BOX = [10.0, 20.0, 10.0]


def test_couette_scene_freezes_the_layer_and_moves_the_walls():
    scene, _, par = scenes.couette_scene(phi=0.5, mu_p=0.2, box=BOX, wall_speed=0.1, seed=3)
    p = scene.particles
    y = p.x[:, 1]
    wall = p.wall
    assert par["walls"] == "couette" and par["flow"] == "couette"
    assert par["y_bottom"] == pytest.approx(4.2) and par["y_top"] == pytest.approx(20.0 - 4.2)
    assert np.all((wall == 1) == (y < par["y_bottom"]))
    assert np.all((wall == 2) == (y > par["y_top"]))
    assert par["n_wall_bottom"] == np.sum(wall == 1) > 20
    assert par["n_wall_top"] == np.sum(wall == 2) > 20
    np.testing.assert_array_equal(p.v[wall == 1, 0], -0.1)
    np.testing.assert_array_equal(p.v[wall == 2, 0], 0.1)
    assert scene.flow.max_shear_rate == pytest.approx(0.2 / (20.0 - 8.4))
    assert 0.4 < par["phi_gap"] < 0.6
    x0 = p.x[np.argsort(p.id)].copy()
    scene.run(50)  # (the scene sorts its particles: compare in id order)
    order = np.argsort(p.id)
    wall = p.wall[order]
    moved = p.x[order] - x0
    moved[:, 0] -= BOX[0] * np.round(moved[:, 0] / BOX[0])
    for w, v in ((1, -0.1), (2, 0.1)):
        np.testing.assert_allclose(moved[wall == w, 0], v * scene.time, rtol=1e-9)
        np.testing.assert_array_equal(moved[wall == w, 1:], 0.0)
    with pytest.raises(ValueError, match="wall_thickness"):
        scenes.couette_scene(phi=0.5, mu_p=0.2, box=BOX, wall_thickness=1.0)
    with pytest.raises(ValueError, match="box Ly"):
        scenes.channel_scene(phi=0.5, mu_p=0.2, box=[10, 5, 10])


def test_channel_momentum_balance_closes_against_the_wall_stresses():
    # Drag toward the Poiseuille profile plays the pressure gradient; in a steady state the
    # walls take all of it: <sum of drag> = A (tau_bottom + tau_top), both walls alike.
    scene, _, par = scenes.channel_scene(phi=0.45, mu_p=0.2, box=BOX, u_max=0.05, seed=2)
    scene.run(3000)  # a few drag relaxation times (m / 6 pi eta a ~ 0.2-0.5) and more
    p = scene.particles

    def momentum():  # of the suspension (the scene sorts its particles: masks afresh)
        free = p.wall == 0
        return (p.mass[free, None] * p.v[free]).sum(axis=0)
    P0 = momentum()
    drag, walls, bottom, top = [], [], [], []
    steps = 6000
    for _ in range(steps):
        scene.run(1)
        o = scene.observables()
        drag.append(o.drag_force[0])
        bottom.append(o.wall_force_bottom[0])
        top.append(o.wall_force_top[0])
        walls.append(o.wall_force_bottom[0] + o.wall_force_top[0])
    P1 = momentum()
    drag, walls = np.array(drag), np.array(walls)
    # Exactly, step by step: dP = dt sum (drag - force on the walls).
    np.testing.assert_allclose(P1[0] - P0[0], scene.dt * np.sum(drag - walls),
                               rtol=1e-9, atol=1e-10 * scene.dt * np.abs(drag).sum())
    # Steady: the averages agree within their error (blocks of 500 steps).
    blocks = (drag - walls).reshape(12, -1).mean(axis=1)
    err = blocks.std(ddof=1) / math.sqrt(len(blocks))
    assert drag.mean() > 0
    assert abs(drag.mean() - walls.mean()) < max(4 * err, 0.02 * drag.mean()), \
        (drag.mean(), walls.mean(), err)
    # Both walls hold the suspension back. (How the load splits between them is not fixed in a
    # run this short: a dense plug may slide on one wall for many strain units.)
    assert np.mean(bottom) > 0 and np.mean(top) > 0


def run_script(*args, env=None, check=True):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          check=check, env=dict(os.environ, **(env or {})))


def test_couette_run_file_and_bitwise_resume(tmp_path):
    common = ["--walls", "couette", "--wall-speed", "0.1", "--phi", "0.5", "--box", "10", "20",
              "10", "--snapshot-every", "100", "--observable-every", "10", "--quiet",
              "--sort-every", "70", "--strain", "0.1", "--checkpoint-every", "200"]
    ref = str(tmp_path / "ref.h5")
    run_script(*common, "--out", ref)
    # Killed while writing its second checkpoint (the first, at step 200, stays whole), then
    # resumed from the first: the file must be the uninterrupted one, bit for bit.
    cut = str(tmp_path / "cut.h5")
    r = run_script(*common, "--out", cut, env={"DENSUS_KILL_AT": "checkpoint:2"}, check=False)
    assert r.returncode == -signal.SIGKILL, r.stderr
    run_script(*common, "--out", cut, "--resume")
    with h5py.File(ref, "r") as a, h5py.File(cut, "r") as b:
        par = a["parameters"].attrs
        assert par["walls"] == "couette" and par["flow"] == "couette"
        wall = a["particles/all/wall"][...]
        assert set(np.unique(wall)) == {0, 1, 2}
        for name in ["wall_stress_bottom", "wall_stress_top", "drag_force"]:
            assert a[f"observables/{name}/value"].shape[1:] == (3,)
        compared = 0
        for group in ("particles/all", "observables"):
            for name, item in a[group].items():
                if isinstance(item, h5py.Group) and "value" in item:
                    np.testing.assert_array_equal(item["step"][...], b[group][name]["step"][...])
                    np.testing.assert_array_equal(item["value"][...], b[group][name]["value"][...],
                                                  err_msg=name)
                    compared += 1
        assert compared > 15
        np.testing.assert_array_equal(wall, b["particles/all/wall"][...])
        # The top wall's particles move at +V in the file's (full-step) velocities.
        v = a["particles/all/velocity/value"][-1]
        np.testing.assert_array_equal(v[wall == 2, 0], 0.1)
        np.testing.assert_array_equal(v[wall == 1, 0], -0.1)
    with open(ref[:-3] + ".xdmf") as f:  # ParaView colours the walls by this attribute
        assert 'Attribute Name="wall"' in f.read()
    # Profiles of the suspension: the wall particles are left out, the bins marked.
    prof = str(tmp_path / "prof.h5")
    out = subprocess.run([ANALYZE, "profiles", ref, "-o", prof, "--t-start", "0"], check=True,
                         capture_output=True, text=True).stdout
    with h5py.File(ref, "r") as a, h5py.File(prof, "r") as f:
        yb, yt = a["parameters"].attrs["y_bottom"], a["parameters"].attrs["y_top"]
        g = f["profiles"]
        y, region, n, phi = (g[k][...] for k in ("y", "wall_region", "n", "phi"))
        w = y[1] - y[0]
        inside = (y + w / 2 <= yb) | (y - w / 2 >= yt)  # bins wholly in a wall layer
        assert inside.sum() >= 4
        np.testing.assert_array_equal(n[inside], 0.0)  # no wall particle is binned
        np.testing.assert_array_equal(region[inside], 2)
        near = (y - w / 2 >= yb) & (y + w / 2 <= yt) & \
            ((y - w / 2 < yb + 2.8) | (y + w / 2 > yt - 2.8))
        np.testing.assert_array_equal(region[near], 1)
        assert np.all(region[(y - w / 2 >= yb + 2.8) & (y + w / 2 <= yt - 2.8)] == 0)
        assert np.all(phi[region == 0] > 0.2)
        assert any("wall particles excluded" in str(x) for x in f.attrs["notes"])
        # The uniform P is the gap interior's mean stress, not the whole box's (which divides
        # the suspension's stress by a volume holding the wall layers), and mu is at that P.
        assert f.attrs["pressure_region"] == "gap interior"
        P, P_local, sxy, mu = (g[k][...] for k in ("P", "P_local", "sigma", "mu"))
        np.testing.assert_allclose(P, np.mean(P_local[region == 0]), rtol=1e-12)
        assert P[0] > 1.2 * f["summary"].attrs["P"]  # the gap is 11.6 of the box's 20 a
        np.testing.assert_allclose(mu, sxy[:, 0, 1] / P, rtol=1e-12)
    # The summary line's migration and phi range are the gap interior's, not the empty layers'.
    line = next(x for x in out.splitlines() if x.startswith("profiles: migration"))
    assert "(the gap's interior, wall_region 0)" in line
    assert float(line.split("phi from ")[1].split()[0]) > 0.2


def test_rods_between_walls():
    scene, _, par = scenes.channel_scene(phi=0.3, mu_p=0.0, box=[12.0, 24.0, 12.0], u_max=0.05,
                                         rods=True, aspect_ratio=2.0, seed=1)
    p = scene.particles
    assert len(scene.bodies) > 10 and par["rods"]
    members = p.body >= 0
    assert np.all(p.wall[members] == 0)
    y = p.x[members, 1]
    assert np.all((y > par["y_bottom"]) & (y < par["y_top"]))
    check = scenes.core.SanityCheck(check_overlaps=True, max_overlap=0.1)
    scene.add_operation(check, scenes.core.Periodic(1))
    scene.run(300)  # no blow-up, no overlaps past 0.1 a'
    assert np.all(scene.particles.wall[scene.particles.body >= 0] == 0)


def test_tabulated_profile_between_walls():
    # Walls at the profile's ends (here -0.05 and +0.1); U_x follows the table across the gap.
    samples = list(np.linspace(-0.05, 0.1, 7))
    scene, _, par = scenes.wall_scene("tabulated", phi=0.5, mu_p=0.2, box=BOX, profile=samples)
    assert par["flow"] == "tabulated_walls" and par["walls"] == "tabulated"
    p = scene.particles
    np.testing.assert_array_equal(p.v[p.wall == 1, 0], -0.05)
    np.testing.assert_array_equal(p.v[p.wall == 2, 0], 0.1)
    y = 0.5 * (par["y_bottom"] + par["y_top"])
    assert scene.flow.ux(y) == pytest.approx(0.025, abs=1e-12)
    with pytest.raises(ValueError, match="profile"):
        scenes.wall_scene("tabulated", phi=0.5, mu_p=0.2, box=BOX)
    with pytest.raises(ValueError, match="profile is for walls = 'tabulated'"):
        scenes.channel_scene(phi=0.5, mu_p=0.2, box=BOX, profile=samples)


def test_host_walls_writer_lays_out_the_wall_observables(tmp_path):
    # Walls that are bodies of another code (YADE): a scene without wall particles whose
    # writer is made with host_walls gets the wall datasets, filled by the host's samples only.
    import densus
    scene, _, par = scenes.shear_scene(phi=0.4, mu_p=0.2, shear_rate=0.01, n=60)
    out = str(tmp_path / "host.h5")
    w = densus.H5MDWriter(scene, out, 5, 5, par, host_walls=True)
    scene.add_operation(w, w.trigger)
    samples = []
    for k in range(3):  # (the writer samples a step's state as that step begins)
        b, t, d = [0.1 * k, -0.2, 0.0], [-0.1 * k, 0.2, 0.0], [1e-3 * k, 0.0, 2.0]
        w.append_host_walls(scene.step, scene.time, b, t, d)
        samples.append((scene.step, b, t, d))
        scene.run(5)
    w.close()
    with h5py.File(out, "r") as f:
        np.testing.assert_array_equal(f["particles/all/wall"][...], np.zeros(60))
        o = f["observables"]
        np.testing.assert_array_equal(o["wall_stress_bottom/step"][...], [s[0] for s in samples])
        np.testing.assert_array_equal(o["wall_stress_bottom/value"][...], [s[1] for s in samples])
        np.testing.assert_array_equal(o["wall_stress_top/value"][...], [s[2] for s in samples])
        np.testing.assert_array_equal(o["drag_force/value"][...], [s[3] for s in samples])
        # the writer's own observables at the same steps, no wall sample of its own
        np.testing.assert_array_equal(o["stress/step"][...], [s[0] for s in samples])
    plain = densus.H5MDWriter(scene, str(tmp_path / "plain.h5"), 5, 5, par)
    with pytest.raises(ValueError, match="append_host_walls needs a writer made with host_walls"):
        plain.append_host_walls(0, 0.0, [0, 0, 0], [0, 0, 0], [0, 0, 0])
    plain.close()
    walled, _, wpar = scenes.couette_scene(phi=0.5, mu_p=0.2, box=BOX, wall_speed=0.1)
    with pytest.raises(ValueError, match="host_walls is for walls that are not particles"):
        densus.H5MDWriter(walled, str(tmp_path / "w.h5"), 5, 5, wpar, host_walls=True)
