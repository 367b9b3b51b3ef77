# Reduced-scale study for a 2-core workstation (measured times in docs/reproduction/README.md):
#   snakemake --cores 2 --configfile workflow/config/small.yaml
# Frictional spheres at mu_p = 0.2 and 0.5, frictionless rods AR 1.5. Sinusoidal boxes
# 8 x 24 x 8 (spheres) and 7 x 21 x 7 (rods), about a quarter of the paper's Ly; homogeneous
# boxes 1:2:1 (edges above twice the neighbour range at these N). kappa keeps the largest
# shear rate 2 pi kappa / Ly at 0.0094 (St < 0.01). Strain 8 of the sinusoidal runs: shear-
# induced migration over Ly/4 (~6a) settles within ~4 strain units here (its time grows as
# Ly^2; ~12 at Ly = 40); the MSER test finds the steady window of every run.
name: small
description: >-
  Reduced-scale reproduction of Bhowmik & Ness (2025): frictional spheres at mu_p = 0.2 and
  0.5, frictionless rods of AR 1.5; homogeneous and sinusoidal runs for the laws and
  collapses, and held-out runs (a Kolmogorov run at a new phi_bar and kappa, a two-harmonic
  flow) for the predictions.
engine:
  integrator: implicit   # --integrator of the scene scripts (implicit | shardlow | explicit); the fastest correct one
  log_term: false        # squeeze-only lubrication, as in the README's validation runs
  threads_per_run: 1     # one run per core: --cores N runs N simulations at once
  seed: 1
analysis:
  bin_width: 1.0
  phi: overlap           # local phi by exact slab overlap: by centre, bins of width a layer
  # du window +-delta (SPEC §6): the paper's 0.1a in a 20a x 20a cross-section holds as many
  # neighbours as +-0.6a in our 8a x 8a one (+-0.8a in the rods' 7a x 7a); with 0.1a over a
  # third of the particles had no neighbour at all (du = 0, a biased Theta_s).
  delta: 0.6
  bootstrap: 50
  weights: paper         # master curves used by the predictions: paper | optimum
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.54, 0.57, 0.59], n: 120, aspect: [1, 2, 1], shear_rate: 0.01, strain: 2.0}
    inhomogeneous: {phi_bar: [0.52, 0.56, 0.60], box: [8, 24, 8], kappa: 0.036, strain: 8}
    unseen:
      kolmogorov: [{phi_bar: 0.58, kappa: 0.03}]
      two_harmonic: [{phi_bar: 0.56, kappa1: 0.026, kappa2: 0.006}]
  spheres_mup0.5:
    particles: spheres
    mu_p: 0.5
    homogeneous: {phi: [0.50, 0.53, 0.555, 0.57], n: 120, aspect: [1, 2, 1], shear_rate: 0.01, strain: 2.0}
    inhomogeneous: {phi_bar: [0.52, 0.56, 0.60], box: [8, 24, 8], kappa: 0.036, strain: 8}
  rods_ar1.5:
    particles: rods
    aspect_ratio: 1.5
    mu_p: 0.0
    delta: 0.8
    homogeneous: {phi: [0.52, 0.56, 0.59, 0.61], n: 80, aspect: [1, 2, 1], shear_rate: 0.01, strain: 2.0}
    inhomogeneous: {phi_bar: [0.55, 0.58, 0.61], box: [7, 21, 7], kappa: 0.0315, strain: 8}
