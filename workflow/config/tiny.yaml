# End-to-end check of the workflow in a few minutes (ctest: workflow_tiny). The physics is
# not converged at this size: the point is that every rule runs and the report is written,
# failures of collapse/predict on such data included.
name: tiny
description: Smoke test of every rule on minute-sized runs (numbers are not physics).
engine:
  integrator: explicit
  log_term: false
  threads_per_run: 1
  seed: 1
analysis:
  bin_width: 1.0
  delta: 0.1
  bootstrap: 5
  weights: paper
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.56], n: 60, aspect: [1, 5, 1], shear_rate: 0.01, strain: 0.2}
    inhomogeneous: {phi_bar: [0.55], box: [5, 20, 5], kappa: 0.03, strain: 0.3}
    unseen:
      kolmogorov: [{phi_bar: 0.57, kappa: 0.025}]
      two_harmonic: [{phi_bar: 0.55, kappa1: 0.02, kappa2: 0.005}]
