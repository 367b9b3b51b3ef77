"""The pybind11 module: numpy views, scene building, input errors."""
import h5py
import numpy as np
import pytest

import densus
from densus import scenes


def small_scene(**kw):
    args = dict(phi=0.5, mu_p=0.2, shear_rate=0.01, n=200, seed=3, log_term=False)
    args.update(kw)
    return scenes.shear_scene(**args)


def test_arrays_are_views_without_copies():
    scene, pairs, _ = small_scene()
    p = scene.particles
    x = p.x
    assert x.shape == (200, 3) and x.dtype == np.float64
    assert not x.flags["OWNDATA"]  # a view on the engine's memory
    x[0, 2] = 1.25
    assert p.x[0, 2] == 1.25
    assert p.radius.shape == (200,)
    assert set(np.unique(p.radius)) == {1.0, 1.4}
    assert p.stress_contact.shape == (200, 3, 3)


@pytest.mark.parametrize("integrator, limiting, dt", [
    ("explicit", "lubrication", 2e-4),  # SPEC §4: the h_c-saturated squeeze sets it
    ("implicit", "contact", 4.89e-3),   # 0.2 sqrt(m_min / k_n): contacts overdamped
    ("shardlow", "contact", 1.22e-3),   # 0.05 sqrt(m_min / k_n)
])
def test_run_gives_finite_rheology_and_reports_time_step(integrator, limiting, dt):
    scene, pairs, params = small_scene(integrator=integrator)
    lim = scene.time_step_limits()
    assert lim.limiting == limiting
    assert scene.dt == pytest.approx(dt, rel=0.05)
    assert params["integrator"] == integrator
    assert pairs.squeeze_split == (integrator != "explicit")
    scene.run(2000)
    o = scene.observables()
    assert np.isfinite(o.mu) and np.isfinite(o.pressure)
    assert o.max_stokes == pytest.approx(0.01 * 1.4 ** 2)
    assert params["phi"] == pytest.approx(0.5, abs=0.01)


@pytest.mark.parametrize("kw, name", [
    (dict(phi=0.9), "phi"),
    (dict(phi=float("nan")), "phi"),
    (dict(mu_p=-0.1), "mu_p"),
    (dict(shear_rate=0.0), "shear_rate"),
    (dict(shear_rate=float("inf")), "shear_rate"),
    (dict(n=1), "n_particles"),
    (dict(integrator="rk4"), "integrator"),
])
def test_bad_input_names_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        small_scene(**kw)


def test_zero_steps_and_bad_radius_rejected():
    scene, _, _ = small_scene()
    with pytest.raises(ValueError, match="steps"):
        scene.run(0)
    with pytest.raises(ValueError, match="radius"):
        scene.particles.add([1.0, 1.0, 1.0], -1.0)
    with pytest.raises(ValueError, match="radius"):
        scene.particles.add([1.0, 1.0, 1.0], 0.0)


def test_flows_by_name_and_unknown_flow():
    assert scenes.make_flow("simple_shear", 10.0, shear_rate=0.1).ux(7.5) == pytest.approx(0.25)
    assert scenes.make_flow("sinusoidal", 40.0, kappa=0.1).ux(10.0) == pytest.approx(0.1)
    tab = scenes.make_flow("tabulated", 40.0, profile=np.sin(2 * np.pi * np.arange(64) / 64))
    assert tab.ux(10.0) == pytest.approx(1.0, abs=1e-6)
    with pytest.raises(ValueError, match="flow = 'couette'"):
        scenes.make_flow("couette", 10.0)
    with pytest.raises(ValueError, match="tabulated profile length"):
        densus.TabulatedFlow([0.0, 1.0], 10.0)


def test_sorting_moves_particles_in_memory_and_ids_follow():
    scene, pairs, params = small_scene()
    assert params["sort_every"] == scenes.DEFAULT_SORT_EVERY and scene.sort_every == 1000
    p = scene.particles
    x = p.x  # a view taken before the sort stays valid and sees the new order
    start = p.x.copy()
    assert np.array_equal(p.id, np.arange(200))
    order = np.random.default_rng(1).permutation(200)
    scene.reorder(order.tolist())
    assert np.array_equal(p.id, order)
    np.testing.assert_array_equal(p.x, start[order])
    scene.sort_particles()
    assert sorted(p.id) == list(range(200)) and not np.array_equal(p.id, np.arange(200))
    np.testing.assert_array_equal(x, p.x)
    np.testing.assert_array_equal(p.x[np.argsort(p.id)], start)  # by id: the same particles
    with pytest.raises(ValueError, match="not a permutation"):
        scene.reorder([0] * 200)
    with pytest.raises(ValueError, match="sort_every"):
        scene.sort_every = -5
    with pytest.raises(ValueError, match="sort_every"):
        small_scene(sort_every=-1)


def test_fast_pair_loop_is_the_default_and_matches_the_generic_one():
    # The vectorised explicit loop (engine/forces/pair_batch.hpp) and the generic one give the
    # same run to rounding; switching it off from Python takes effect.
    runs = []
    for fast in (True, False):
        scene, pairs, _ = small_scene(phi=0.56, log_term=True)
        assert pairs.fast_path
        pairs.fast_path = fast
        scene.run(1500)
        runs.append((scene.observables(), pairs.active_pair_builds, scene.particles.x.copy()))
    (fast_obs, fast_builds, fast_x), (gen_obs, gen_builds, gen_x) = runs
    assert fast_builds > 0 and gen_builds == 0
    assert fast_obs.pressure == pytest.approx(gen_obs.pressure, rel=1e-7)
    assert fast_obs.shear_stress == pytest.approx(gen_obs.shear_stress, rel=1e-7)
    assert np.max(np.abs(fast_x - gen_x)) < 1e-8


def test_checkpoint_needs_only_the_scene(tmp_path):
    # The scene holds the contact springs and squeeze impulses: its checkpoint is the one the
    # form with the pair engine writes, and restores the same run.
    scene, pairs, _ = scenes.shear_scene(phi=0.55, mu_p=0.2, shear_rate=0.01, n=80, seed=3)
    scene.run(300)
    new, old = str(tmp_path / "new.h5"), str(tmp_path / "old.h5")
    densus.save_checkpoint(scene, new)
    densus.save_checkpoint(scene, pairs, old)
    with h5py.File(new, "r") as a, h5py.File(old, "r") as b:
        assert len(a["checkpoint/contact_pairs"]) > 0
        for name in a["checkpoint"]:
            np.testing.assert_array_equal(a["checkpoint"][name][...], b["checkpoint"][name][...])
    runs = []
    for restore in (lambda s, p: densus.restore_checkpoint(s, new),
                    lambda s, p: densus.restore_checkpoint(s, p, old)):
        s, p, _ = scenes.shear_scene(phi=0.55, mu_p=0.2, shear_rate=0.01, n=80, seed=3)
        restore(s, p)
        s.run(100)
        runs.append(np.array(s.particles.x))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_sanity_check_overlaps_without_the_pair_engine():
    box = densus.Box(10.0, 10.0, 10.0)
    scene = densus.Scene(box, densus.SimpleShear(0.01, 10.0))
    scene.particles.add([5.0, 5.0, 5.0], 1.0, 1.0, 0)
    scene.particles.add([5.0 + 2.0 - 0.15, 5.0, 5.0], 1.4, 1.0, 1)
    pairs = densus.PairForces(densus.Lubrication(log_term=False), densus.HookeanContact(mu_p=0.2))
    scene.forces = [pairs]
    scene.add_operation(densus.SanityCheck(check_overlaps=True))
    scene.integrator = densus.SplitIntegrator()
    scene.choose_time_step()
    with pytest.raises(densus.BlowUpError, match=r"pair \(0, 1\) overlaps"):
        scene.run(1)


def test_engines_declare_their_stage():
    scene, _, _ = scenes.shear_scene(phi=0.5, mu_p=0.2, shear_rate=0.01, n=40, seed=3)
    S = densus.Stage
    assert [e.stage for e in scene.engines] == [S.force, S.force, S.force_split, S.integrate]
    assert densus.SanityCheck().stage == S.observe
    assert densus.RigidBodyIntegrator().stage == S.integrate


def test_scene_structure_and_triggers():
    scene, pairs, _ = scenes.shear_scene(phi=0.5, mu_p=0.2, shear_rate=0.01, n=40, seed=3)
    assert [e.name for e in scene.forces] == ["PairForces", "StokesDrag"]
    assert isinstance(scene.integrator, densus.SplitIntegrator)
    assert scene.integrator.squeeze.scheme == "implicit"
    check = densus.SanityCheck(check_overlaps=True)
    scene.add_operation(check, densus.Periodic(2, 1))
    assert [e.name for e in scene.engines] == ["PairForces", "StokesDrag", "LubricationSplitting",
                                               "SanityCheck", "VelocityVerlet"]
    (engine, trigger), = scene.operations
    assert engine is check and trigger.period == 2 and trigger.phase == 1
    scene.run(4)
    assert check.scans >= 1
    assert scene.remove_operation(check) and not scene.operations
    t = densus.Or([densus.Periodic(5), densus.On(7)])
    assert [s for s in range(12) if t(s)] == [0, 5, 7, 10]
    # Explicit: no squeeze split, the pair engine applies the squeeze force.
    scene.integrator = densus.SplitIntegrator()
    scene.run(1)
    assert not pairs.squeeze_split
    with pytest.raises(AttributeError):
        scene.engines = []
