# Dry-run check (ctest workflow_one_seed): engine.seed, the one-seed form of engine.seeds.
name: one_seed
engine:
  integrator: null
  threads_per_run: 1
  seed: 3
analysis: {bin_width: 1.0, delta: 0.1, bootstrap: 5}
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.56], n: 100, aspect: [1, 2, 1], shear_rate: 0.01, strain: 0.2}
    inhomogeneous: {phi_bar: [0.55], box: [8, 16, 8], kappa: 0.024, strain: 0.3}
