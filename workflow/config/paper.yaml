# The paper's study (Bhowmik & Ness, J. Rheol. 69, 423 (2025)), meant for a cluster:
#   snakemake --profile workflow/profiles/slurm --configfile workflow/config/paper.yaml
# Spheres: box 20 x 100 x 20, phi_bar 0.48-0.62, mu_p 0.1-0.4 and 0.5; homogeneous series in
# boxes of the same shape (1:5:1) over the matching phi range. Rods AR 1.5, 2, 3 in
# 25 x 80 x 25, phi_bar 0.49-0.65. kappa keeps the largest shear rate 2 pi kappa / Ly at 0.01
# (St <= 0.01). Strains: in-run profile sums every 0.1 strain (the workflow's output settings,
# workflow/rules/common.smk OUTPUT), so the second half of a strain-100 run holds ~500
# samples of the profiles (samples closer in strain are correlated), snapshots every 2 strain.
# Cost, from the measured CPU-s per member-step (7.0e-7 for spheres, 1.86x for rod members, one
# thread; more with 4 threads per run by their parallel efficiency) and bytes per sample
# (workflow/scripts/cost_estimate.py; `snakemake -n` prints the same line):
# estimate: 136 runs, 241 CPU-hours, 3.54 GB of run files
name: paper
description: The paper's study at full scale (spheres 20 x 100 x 20, rods 25 x 80 x 25).
engine:
  integrator: implicit
  log_term: false
  threads_per_run: 4
  seeds: [1]
  dt_estimate: {explicit: 2.0e-4, implicit: 4.89e-3, shardlow: 1.22e-3}  # run-time estimates only
  seconds_per_particle_step: 7.0e-7   # measured on the small study (one thread), for the estimates
analysis:
  bin_width: 1.0
  phi: overlap           # local phi by exact slab overlap: by centre, bins of width a layer
  delta: 0.1
  bootstrap: 200
  weights: paper
  weights_also: [optimum]  # the same predictions with the optimised weights, as a report table
  closure: auto
sphere_series: &spheres
  particles: spheres
  homogeneous: {phi: [0.48, 0.50, 0.52, 0.54, 0.55, 0.56, 0.57, 0.58, 0.59], n: 2500, aspect: [1, 5, 1], shear_rate: 0.01, strain: 20}
  inhomogeneous: {phi_bar: [0.48, 0.50, 0.52, 0.54, 0.56, 0.58, 0.60, 0.62], box: [20, 100, 20], kappa: 0.159, strain: 100}
rod_series: &rods
  particles: rods
  mu_p: 0.0
  homogeneous: {phi: [0.49, 0.52, 0.55, 0.57, 0.59, 0.60, 0.61, 0.62], n: 2000, aspect: [1, 3.2, 1], shear_rate: 0.01, strain: 20}
  # The paper's rod series reaches phi_bar 0.65: above the rod packer's 0.62 the scripts start
  # from a packing at 0.61 compressed under shear (scenes.dense_packing).
  inhomogeneous: {phi_bar: [0.49, 0.52, 0.55, 0.58, 0.60, 0.62, 0.63, 0.65], box: [25, 80, 25], kappa: 0.127, strain: 100}
systems:
  spheres_mup0.1:
    <<: *spheres
    mu_p: 0.1
    unseen:
      kolmogorov: [{phi_bar: 0.595, kappa: 0.159}]
      two_harmonic: [{phi_bar: 0.58, kappa1: 0.1, kappa2: 0.025}]
  spheres_mup0.2: {<<: *spheres, mu_p: 0.2}
  spheres_mup0.3: {<<: *spheres, mu_p: 0.3}
  spheres_mup0.4: {<<: *spheres, mu_p: 0.4}
  spheres_mup0.5: {<<: *spheres, mu_p: 0.5}
  rods_ar1.5:
    <<: *rods
    aspect_ratio: 1.5
    unseen:
      kolmogorov: [{phi_bar: 0.615, kappa: 0.127}]
  rods_ar2:   {<<: *rods, aspect_ratio: 2.0}
  rods_ar3:   {<<: *rods, aspect_ratio: 3.0}
