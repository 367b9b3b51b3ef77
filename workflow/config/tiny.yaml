# End-to-end check of the workflow in a few minutes (ctest: workflow_tiny). The physics is
# not converged at this size: the point is that every rule runs and the report is written,
# failures of collapse/predict on such data included.
name: tiny
description: Smoke test of every rule on minute-sized runs (numbers are not physics).
engine:
  integrator: null   # the engine default
  log_term: false
  threads_per_run: 1
  seeds: [1, 2]      # two seeds: the seed average (rule average) is exercised too
# the workflow's output settings at the strains of these runs: ~20 in-run samples per run, a
# snapshot every 0.1 strain
output: {profile_strain: 0.01, snapshot_strain: 0.1}
analysis:
  bin_width: 1.0
  phi: overlap           # local phi by exact slab overlap: by centre, bins of width a layer
  delta: 0.1
  bootstrap: 5
  weights: paper
  weights_also: [optimum]  # the same predictions with the optimised weights, as a report table
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.53, 0.56, 0.58], n: 100, aspect: [1, 2, 1], shear_rate: 0.01, strain: 0.2}
    inhomogeneous: {phi_bar: [0.55], box: [8, 16, 8], kappa: 0.024, strain: 0.3}
    unseen:
      kolmogorov: [{phi_bar: 0.57, kappa: 0.02}]
      two_harmonic: [{phi_bar: 0.55, kappa1: 0.016, kappa2: 0.004}]
      # a tabulated U(y) (triangle wave, amplitude 0.03) in a box of its own
      profile: [{phi_bar: 0.55, profile: workflow/config/flows/triangle_Ly16.csv, box: [8, 16, 8]}]
