# Reduced-scale study: finishes on a 2-core workstation in about an hour of wall time
# (measured times in docs/reproduction/README.md). Boxes keep the paper's 1:5:1 shape for
# spheres and 1:3.2:1 for rods at a quarter of the paper's Ly; strains are long enough for the
# MSER test to find a steady state in every run.
#   snakemake --cores 2 --configfile workflow/config/small.yaml
name: small
description: >-
  Reduced-scale reproduction of Bhowmik & Ness (2025): frictional spheres at mu_p = 0.2 and
  0.5, frictionless rods AR 1.5; homogeneous and sinusoidal runs, held-out Kolmogorov and
  two-harmonic runs for the predictions.
engine:
  integrator: null       # explicit | split (passed to the scene scripts as --integrator); null: engine default
  log_term: false        # the paper's lubrication is squeeze-dominated; as in the README runs
  threads_per_run: 1     # one run per core: --cores N runs N simulations at once
  seed: 1
analysis:
  bin_width: 1.0
  delta: 0.1
  bootstrap: 30
  weights: paper         # master curves used by the predictions: paper | optimum
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.54, 0.57, 0.59], n: 250, aspect: [1, 5, 1], shear_rate: 0.01, strain: 2.0}
    inhomogeneous: {phi_bar: [0.52, 0.56, 0.60], box: [6, 30, 6], kappa: 0.045, strain: 12}
    unseen:
      kolmogorov: [{phi_bar: 0.58, kappa: 0.04}]
      two_harmonic: [{phi_bar: 0.56, kappa1: 0.03, kappa2: 0.008}]
  spheres_mup0.5:
    particles: spheres
    mu_p: 0.5
    homogeneous: {phi: [0.50, 0.53, 0.555, 0.57], n: 250, aspect: [1, 5, 1], shear_rate: 0.01, strain: 2.0}
    inhomogeneous: {phi_bar: [0.52, 0.56, 0.60], box: [6, 30, 6], kappa: 0.045, strain: 12}
  rods_ar1.5:
    particles: rods
    aspect_ratio: 1.5
    mu_p: 0.0
    homogeneous: {phi: [0.52, 0.56, 0.59, 0.61], n: 150, aspect: [1, 3.2, 1], shear_rate: 0.01, strain: 2.0}
    inhomogeneous: {phi_bar: [0.55, 0.58, 0.61], box: [7, 22.4, 7], kappa: 0.033, strain: 12}
