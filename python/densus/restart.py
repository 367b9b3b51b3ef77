"""A scene from its run file alone: the builder of densus.scenes (densus.wall_scenes between
walls) called with the run's /parameters, then the state of its checkpoint put back, so that a run can be continued (or
inspected at its last checkpoint) from Python without the options that started it::

    scene, parameters = densus.restart.scene_from_run("runs/shear.h5")
    scene.run(1000)

The checkpoint holds the dynamic state (positions, velocities, springs, squeeze impulses,
clock, box height); the run file's /parameters hold what builds the same forces, flow and
integrator. The packing is rebuilt from its seed (cheap, reproducible) only to give the
scene its particles, whose state the checkpoint then replaces.
"""
import math
import os

from . import scenes
from .resume_check import restore_newest


def _scalar(v):
    if isinstance(v, bytes):
        return v.decode()
    if hasattr(v, "item") and getattr(v, "size", 1) == 1:
        return v.item()
    return v  # arrays (the engine list)


def _read_parameters(run_file):
    import h5py
    try:
        f = h5py.File(run_file, "r", swmr=True)
    except OSError:
        f = h5py.File(run_file, "r")
    with f:
        if "parameters" not in f:
            raise ValueError(f"{run_file} is not a densus run file (no /parameters)")
        g = f["parameters"]
        p = {k: _scalar(v) for k, v in g.attrs.items()}
        if "flow_samples" in g:
            p["flow_samples"] = [float(u) for u in g["flow_samples"][...]]
    return p


def _common(p):
    """The builder arguments every scene kind shares."""
    return dict(phi=p["phi_target"], mu_p=p["mu_p"], seed=int(p["seed"]),
                log_term=bool(p["log_term"]), k_n=p["k_n"], k_t=p["k_t"], h_c=p["h_c"],
                h_out=p["h_out"], skin=p["skin"], dt=p["dt"], integrator=p["integrator"],
                ambient_strain=bool(p["ambient_strain"]), sort_every=int(p["sort_every"]),
                rods=bool(p.get("rods", 0)), aspect_ratio=p.get("aspect_ratio", 2.0))


def _same_box(scene, edges):
    return all(math.isclose(a, b, rel_tol=1e-12) for a, b in zip(scene.box.edges, edges))


def _shear(p, edges):
    kw = _common(p)
    if p.get("pressure_control"):
        kw.update(pressure=p["pressure_target"], pressure_measure=p["pressure_measure"],
                  barostat_strain=p["barostat_strain"])
        if "viscous_number_target" in p:
            kw["viscous_number"] = p["viscous_number_target"]
        else:
            kw["shear_rate"] = p["shear_rate"]
    else:
        kw["shear_rate"] = p["shear_rate"]
    # Started from a particle number (box from phi and an aspect) or from a box: the number
    # path gives the stored box to rounding when it was the one taken.
    n = p.get("n_bodies") if kw["rods"] else p.get("n_particles")
    aspect = (1.0, edges[1] / edges[0], edges[2] / edges[0])
    built = scenes.shear_scene(n=int(n), aspect=aspect, **kw)
    if _same_box(built[0], edges):
        return built
    return scenes.shear_scene(box=list(edges), **kw)


def _kolmogorov(p, edges):
    kw = _common(p)
    if p["flow"] == "tabulated":
        if "flow_samples" not in p:
            raise ValueError("the run's tabulated flow has no samples in the file "
                             "(/parameters/flow_samples): rebuild it with the script's "
                             "--profile and --resume instead")
        return scenes.kolmogorov_scene(kappa=None, box=list(edges), profile=p["flow_samples"],
                                       **kw)
    return scenes.kolmogorov_scene(kappa=p["kappa"], box=list(edges), **kw)


def _walls(p, edges):
    from .wall_scenes import wall_scene
    kw = _common(p)
    kw.update(box=list(edges), gap=p["gap"], wall_thickness=p["wall_thickness"])
    if p["walls"] == "couette":
        kw["wall_speed"] = p["wall_speed"]
    elif p["walls"] == "channel":
        kw["u_max"] = p["u_max"]
    else:
        if "flow_samples" not in p:
            raise ValueError("the run's tabulated wall flow has no samples in the file "
                             "(/parameters/flow_samples): rebuild it with the script's "
                             "--profile and --resume instead")
        kw["profile"] = p["flow_samples"]
    return wall_scene(p["walls"], **kw)


BUILDERS = {"simple_shear": _shear, "sinusoidal": _kolmogorov, "tabulated": _kolmogorov,
            "couette": _walls, "channel": _walls, "tabulated_walls": _walls}


def scene_from_run(run_file, checkpoint=None):
    """(scene, parameters) of the run in `run_file` at its checkpoint (default
    `<run_file>.checkpoint.h5`, or the previous one if that is damaged)."""
    if not os.path.exists(run_file):
        raise ValueError(f"run file {run_file} does not exist")
    checkpoint = checkpoint or run_file + ".checkpoint.h5"
    if not os.path.exists(checkpoint):
        raise ValueError(f"the run {run_file} has no checkpoint {checkpoint} (it was stopped "
                         "before its first one)")
    p = _read_parameters(run_file)
    build = BUILDERS.get(p.get("flow"))
    if build is None:
        raise ValueError(f"{run_file}: flow {p.get('flow')!r} is not one scene_from_run "
                         f"rebuilds (it rebuilds {', '.join(BUILDERS)})")
    scene, _, parameters = build(p, (p["Lx"], p["Ly"], p["Lz"]))
    restore_newest(scene, checkpoint)
    return scene, parameters
