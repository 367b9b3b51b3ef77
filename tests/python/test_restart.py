"""densus.restart.scene_from_run: a scene rebuilt from its run file and checkpoint alone
continues exactly as the scene that wrote them (shear, Kolmogorov, tabulated flow, rods,
pressure-imposed, and between walls: Couette, channel, tabulated, rods)."""
import h5py
import numpy as np
import pytest

from densus import restart, scenes, wall_scenes

CASES = {
    "shear": lambda: scenes.shear_scene(phi=0.52, mu_p=0.2, shear_rate=0.01, n=80, seed=3),
    "shear_box": lambda: scenes.shear_scene(phi=0.52, mu_p=0.2, shear_rate=0.01,
                                            box=[9.0, 11.0, 9.0], seed=2),
    "kolmogorov": lambda: scenes.kolmogorov_scene(phi=0.5, mu_p=0.2, kappa=0.05,
                                                  box=[8.0, 16.0, 8.0], seed=4),
    "tabulated": lambda: scenes.kolmogorov_scene(phi=0.5, mu_p=0.2, kappa=None,
                                                 box=[8.0, 16.0, 8.0], seed=4,
                                                 profile=[0.0, 0.04, 0.0, -0.03, 0.01]),
    "rods": lambda: scenes.shear_scene(phi=0.5, mu_p=0.0, shear_rate=0.01, n=40, seed=5,
                                       rods=True, aspect_ratio=1.5),
    "pressure": lambda: scenes.shear_scene(phi=0.52, mu_p=0.2, n=80, seed=3, pressure=1.0,
                                           viscous_number=0.02),
    "couette": lambda: wall_scenes.couette_scene(phi=0.5, mu_p=0.2, box=[8.0, 0.0, 8.0],
                                                 gap=10.0, wall_speed=0.05, seed=2),
    "channel": lambda: wall_scenes.channel_scene(phi=0.5, mu_p=0.2, box=[8.0, 0.0, 8.0],
                                                 gap=10.0, u_max=0.05, seed=3),
    "tabulated_walls": lambda: wall_scenes.wall_scene(
        "tabulated", phi=0.5, mu_p=0.2, box=[8.0, 0.0, 8.0], gap=10.0, seed=4,
        profile=[0.0, 0.03, 0.04, 0.02, 0.0]),
    "channel_rods": lambda: wall_scenes.channel_scene(phi=0.45, mu_p=0.0, box=[8.0, 0.0, 8.0],
                                                      gap=14.0, u_max=0.05, seed=5, rods=True,
                                                      aspect_ratio=1.5),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_scene_from_run_continues_exactly(tmp_path, case):
    scene, pairs, params = CASES[case]()
    out = str(tmp_path / f"{case}.h5")
    scenes.run(scene, pairs, params, out, 0.01, 100, quiet=True)
    again, rebuilt_params = restart.scene_from_run(out)
    assert again.step == scene.step and again.dt == scene.dt
    assert [e.name for e in again.engines] == [e.name for e in scene.engines]
    np.testing.assert_array_equal(again.particles.x, scene.particles.x)
    np.testing.assert_array_equal(again.box.edges, scene.box.edges)
    scene.run(50)
    again.run(50)
    np.testing.assert_array_equal(again.particles.x, scene.particles.x)
    np.testing.assert_array_equal(again.particles.v, scene.particles.v)
    assert again.observables().pressure == scene.observables().pressure
    assert rebuilt_params["flow"] == params["flow"]
    samples = {"tabulated": [0.0, 0.04, 0.0, -0.03, 0.01],
               "tabulated_walls": [0.0, 0.03, 0.04, 0.02, 0.0]}
    if case in samples:
        with h5py.File(out, "r") as f:
            np.testing.assert_array_equal(f["parameters/flow_samples"][...], samples[case])


def test_scene_from_run_names_what_is_missing(tmp_path):
    with pytest.raises(ValueError, match="does not exist"):
        restart.scene_from_run(str(tmp_path / "none.h5"))
    with h5py.File(tmp_path / "bare.h5", "w"):
        pass
    open(tmp_path / "bare.h5.checkpoint.h5", "w").close()
    with pytest.raises(ValueError, match="no /parameters"):
        restart.scene_from_run(str(tmp_path / "bare.h5"))
    with h5py.File(tmp_path / "nock.h5", "w") as f:
        f.create_group("parameters")
    with pytest.raises(ValueError, match="no checkpoint"):
        restart.scene_from_run(str(tmp_path / "nock.h5"))
