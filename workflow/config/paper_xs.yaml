# The paper's cross-section (20a x 20a) for spheres at mu_p = 0.2, at a box height a 2-core
# workstation can run (Ly = 40 instead of the paper's 100: migration takes ~12 strain units
# there, the time growing as Ly^2):
#   snakemake --cores 2 --configfile workflow/config/paper_xs.yaml
# It tests the predictions where the small study's 10a x 10a boxes are too narrow (their seed
# spread is 0.023 in phi and 33 % in J; a cross-section four times larger cuts that ~1.6x and
# ~2.8x) and at the paper's own held-out state, phi_bar 0.595 (its Fig. 7), plus phi_bar 0.54.
# Every state point with two seeds.
# Cost, from the small study's measured 6.7-8.7e-7 CPU-s per particle-step (one thread):
# sinusoidal runs ~1120 spheres x 2.2e4 steps per strain unit x 24 = ~420 CPU-s each (8 runs),
# held-out runs ~460 CPU-s each (4), homogeneous N 1000 to strain 5 ~90 CPU-s each (12):
# ~6300 CPU-s, ~1 h on an idle 2-core workstation (one run per core). Disk: ~45 MB of run files
# with the workflow's output settings (in-run profile sums, snapshots every 2 strain, float32,
# compressed; ~8 GB with a snapshot per 0.01 strain); `snakemake -n` prints the estimate.
name: paper_xs
description: >-
  Frictional spheres at mu_p = 0.2 in the paper's 20a x 20a cross-section (box 20 x 40 x 20),
  two seeds per state point: homogeneous series (N 1000) up to near phi_J^H, four sinusoidal
  phi_bar for the laws and collapse, and held-out Kolmogorov runs at the paper's phi_bar 0.595
  and at 0.54, compared with the seed-averaged profiles.
engine:
  integrator: implicit
  log_term: false
  threads_per_run: 1
  seeds: [1, 2]
  dt_estimate: {explicit: 2.0e-4, implicit: 4.89e-3, shardlow: 1.22e-3}
  seconds_per_particle_step: 7.0e-7
analysis:
  bin_width: 1.0
  phi: overlap
  # du window +-delta: 0.1a in the paper's 20a x 20a cross-section (SPEC §6)
  delta: 0.1
  bootstrap: 50
  weights: paper
  weights_also: [optimum]
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.53, 0.555, 0.575, 0.59, 0.60], n: 1000, aspect: [1, 2, 1], shear_rate: 0.01, strain: 5.0}
    inhomogeneous: {phi_bar: [0.50, 0.55, 0.59, 0.60], box: [20, 40, 20], kappa: 0.06, strain: 24}
    unseen:
      kolmogorov: [{phi_bar: 0.595, kappa: 0.045, strain: 20}, {phi_bar: 0.54, kappa: 0.045, strain: 20}]
