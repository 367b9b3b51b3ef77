"""densus: DEM of dense non-Brownian suspensions (frictional spheres, rods) in a viscous liquid.

Units (SPEC.md §1): small radius a = 1, viscosity eta = 1, density rho = 1.

A scene is particles + box + flow and a step of fixed structure (as HOOMD-blue's): force
engines, one integrator, operations on triggers (writers, checks), updaters, after-step
operations on triggers (checkpoints, progress)::

    import densus
    pack = densus.random_packing(phi=0.55, n=1000, seed=1)
    scene = densus.Scene(pack.box, densus.SimpleShear(0.01, pack.box.edges[1]))
    for x, a, s in zip(pack.x, pack.radius, pack.species):
        scene.particles.add(x, a, 1.0, s)
    pairs = densus.PairForces(densus.Lubrication(), densus.HookeanContact(mu_p=0.2))
    scene.forces = [pairs, densus.StokesDrag()]
    scene.integrator = densus.SplitIntegrator()  # explicit; or SplitIntegrator(
    #     densus.LubricationSplitting(pairs)) for the implicit squeeze
    scene.choose_time_step()
    scene.run(1000)
    print(scene.observables().mu)

`densus.scenes` builds the standard scenes; `densus.progress` shows progress of long runs;
`densus.restart.scene_from_run(file)` rebuilds a run's scene at its checkpoint.
"""
from ._densus import *  # noqa: F401,F403
from ._densus import __version__  # noqa: F401
