# Dry-run check (ctest workflow_nonlocal_closure): predict's closure options from the config,
# xi fitted on the system's training IH seed averages and a fixed phi_J^IH.
name: nonlocal_closure
engine:
  integrator: null
  threads_per_run: 1
  seed: 1
analysis: {bin_width: 1.0, delta: 0.1, bootstrap: 5, xi: fit, phi_JIH: 0.64}
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.55], n: 100, aspect: [1, 2, 1], shear_rate: 0.01, strain: 0.2}
    inhomogeneous: {phi_bar: [0.50, 0.55], box: [8, 16, 8], kappa: 0.024, strain: 0.3}
    unseen:
      kolmogorov: [{phi_bar: 0.52, strain: 0.3}]
