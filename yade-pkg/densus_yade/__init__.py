"""densus_yade: densus' suspension hydrodynamics inside YADE scripts, and YADE scenes run by
densus. Works through YADE's Python (no rebuild of YADE); the forces come from the densus C++
kernels (densus.kernels).

In a ``yade -n -x`` script (with build/python and yade-pkg on sys.path)::

    import densus_yade as dy
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()],
                                 [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 dy.engine(dy.StokesDrag("shear"), dy.Lubrication(log_term=False)),
                 NewtonIntegrator(damping=0)]

    scene = dy.to_densus(O)        # run a YADE scene in densus ...
    scene.choose_time_step(); scene.run(10000)
    dy.from_densus(scene, O)       # ... and continue in YADE

Units: the YADE scene's own (give eta in them); SPEC.md's defaults are a = eta = rho = 1.
"""
from ._densus import densus, kernels  # noqa: F401
from .forces import Cell, Lubrication, Spheres, StokesDrag  # noqa: F401
from .runner import DensusForces, engine, engine_of  # noqa: F401
from .bridge import from_densus, to_densus  # noqa: F401
from .yade_io import YadeSpheres, cell_of  # noqa: F401
