# Reduced-scale study for a 2-core workstation:
#   snakemake --cores 2 --configfile workflow/config/small.yaml
# Frictional spheres at mu_p = 0.2 and 0.5, frictionless rods AR 1.5; every state point run
# with two seeds (fit and collapse use both, predictions are compared with the seed average).
# Cost (measured, docs/reproduction/README.md "Time"): ~4100-4500 CPU-s, ~35-40 min on an
# idle 2-core machine (one run per core), at the implicit integrator's automatic dt 4.89e-3.
# Model for the estimates: ~7e-7 CPU-s per sphere-step (8.7e-7 in simple shear at N 300),
# 1.3e-6 per rod member-step, ~2.2e4 steps per strain unit at the largest rate 0.0094.
# Why these sizes:
# - two seeds per state point: at 10a x 10a cross-sections layering makes phi(y) of one seed
#   scatter ~0.03 per bin of width a and P 10-20 % near jamming, so the seed spread is measured
#   (the report's "Seed spread" table) and predictions are judged on seed averages;
# - sinusoidal strain 24 (spheres) and 28 (rods), held-out runs 20 and 10: migration takes
#   ~12 strain units at Ly = 40 (~8 at Ly = 32), and the steady window (MSER on P, mu and the
#   migration amplitude) is what is left;
# - homogeneous N 300 (spheres; box 12.6 x 25.2 x 12.6): a box large enough near phi_J^H for
#   ~190 CPU-s per seed;
# - sinusoidal (training) boxes 10 x 40 x 10 (spheres, ~250-310 particles) and 8 x 32 x 8
#   (rods, ~320-350 member spheres), 0.4 of the paper's Ly; kappa keeps the largest shear rate
#   2 pi kappa / Ly at 0.0094 (St < 0.01); denser phi_bar than listed jam in these boxes;
# - homogeneous series: six points per system up to just below phi_J^H (~0.62, ~0.60; rods to
#   0.61, the rod packer reaches ~0.62), enough for the split F1a fit (separate eta_0, phi_J
#   for H and IH data) and eta_0^IH/eta_0^H;
# - held out (never in fit or collapse; phi_bar within 0.50-0.60): spheres mu_p 0.2 Kolmogorov
#   at a phi_bar and a kappa not trained on, and a two-harmonic flow; one Kolmogorov run at a
#   new phi_bar for mu_p 0.5 and for rods.
name: small
description: >-
  Reduced-scale reproduction of Bhowmik & Ness (2025): frictional spheres at mu_p = 0.2 and
  0.5, frictionless rods of AR 1.5, every state point with two seeds; homogeneous (6, 6 and 6
  points up to near phi_J^H) and sinusoidal runs (4, 3 and 2 phi_bar, boxes 10 x 40 x 10 and
  8 x 32 x 8, strain 24 and 28) for the laws and collapses, and held-out runs (Kolmogorov at
  a new phi_bar, at mu_p 0.2 also a new kappa; a two-harmonic flow) for the predictions,
  compared with the seed-averaged profiles.
engine:
  integrator: implicit   # --integrator of the scene scripts (implicit | shardlow | explicit); the fastest correct one
  log_term: false        # squeeze-only lubrication, as in the README's validation runs
  threads_per_run: 1     # one run per core: --cores N runs N simulations at once
  seeds: [1, 2]          # every state point once per seed (run names end in _s<seed>)
  dt_estimate: {explicit: 2.0e-4, implicit: 4.89e-3, shardlow: 1.22e-3}  # run-time estimates only (the engine picks dt; implicit: its automatic 4.89e-3)
  seconds_per_particle_step: 7.0e-7   # measured here (one thread; spheres 6.7-8.7e-7, rod members 1.3e-6), for the run-time estimates
analysis:
  bin_width: 1.0
  phi: overlap           # local phi by exact slab overlap: by centre, bins of width a layer
  # du window +-delta (SPEC §6): the paper's 0.1a in a 20a x 20a cross-section (a window of
  # 80 a^3) holds as many neighbours as +-0.4a in our 10a x 10a one (+-0.6a in the rods'
  # 8a x 8a); with 0.1a a third of the particles had no neighbour at all (du = 0, a biased
  # Theta_s).
  delta: 0.4
  bootstrap: 50
  weights: paper         # master curves used by the predictions: paper | optimum
  weights_also: [optimum]  # the same predictions again with these, as a table in the report
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    # phi 0.61 is at jamming at N 300 (P ~10-20, J ~5e-4) and blew up with seed 2 (overlap
    # 0.1a' at strain 2.0): left out, so the series stops at 0.60 (study 1, N 150: up to 0.61)
    # Gains two J-imposed (pressure-imposed) points near jamming: they reach phi 0.607 and
    # 0.614, past the volume-imposed series' end; with them the fit's phi_J^H is ~3x better
    # determined (docs/reproduction/pressure/README.md §3).
    homogeneous: {phi: [0.50, 0.53, 0.555, 0.575, 0.59, 0.60], viscous_number: [1.0e-3, 1.0e-4],
                  phi_start: [0.602, 0.6086], max_pressure: 10,
                  n: 300, aspect: [1, 2, 1], shear_rate: 0.01, strain: 5.0}
    # phi_bar 0.61 shear-jams here (no flow after strain 4; see docs/reproduction/README.md)
    inhomogeneous: {phi_bar: [0.50, 0.55, 0.59, 0.60], box: [10, 40, 10], kappa: 0.06, strain: 24}
    unseen:
      kolmogorov: [{phi_bar: 0.54, kappa: 0.045, strain: 20}]
      # predict_nbins 20: the momentum balance has no solution on bins of a here (the stress
      # jump across the stagnation planes, docs/predict.md §8); on bins of 2a it has, with
      # both weight sets; predict says so itself when refused.
      two_harmonic: [{phi_bar: 0.575, kappa1: 0.044, kappa2: 0.008, strain: 20, predict_nbins: 20}]
  spheres_mup0.5:
    particles: spheres
    mu_p: 0.5
    # phi 0.585 is at jamming here (P ~20, J ~5e-4) and blew up (overlap 0.1a'): left out
    # Two J-imposed points near jamming, as for mu_p 0.2 (P at most 4: at 10 the frictional
    # network took pairs to the 0.1 a' overlap limit).
    homogeneous: {phi: [0.48, 0.51, 0.535, 0.55, 0.565, 0.575], viscous_number: [1.0e-3, 1.0e-4],
                  phi_start: [0.5768, 0.5872], max_pressure: 4,
                  n: 300, aspect: [1, 2, 1], shear_rate: 0.01, strain: 5.0}
    # phi_bar 0.59 and 0.62 shear-jam at mu_p 0.5 (u_x uniform, P constant; see
    # docs/reproduction/README.md), so the series stops at 0.57
    inhomogeneous: {phi_bar: [0.50, 0.55, 0.57], box: [10, 40, 10], kappa: 0.06, strain: 24}
    unseen:
      kolmogorov: [{phi_bar: 0.54, strain: 20}]
  rods_ar1.5:
    particles: rods
    aspect_ratio: 1.5
    mu_p: 0.0
    delta: 0.6
    # Rods in simple shear blew up with engine c253d04 (and 47d44cd) at every dt tried, an
    # engine bug at the Lees-Edwards boundary fixed in eaad26f; the homogeneous rod runs were
    # made after it, at the engine's automatic implicit dt (4.89e-3 since 47d44cd).
    homogeneous: {phi: [0.50, 0.54, 0.57, 0.59, 0.60, 0.61], n: 80, aspect: [1, 2, 1], shear_rate: 0.01, strain: 3.0}
    inhomogeneous: {phi_bar: [0.56, 0.61], box: [8, 32, 8], kappa: 0.048, strain: 28}
    unseen:
      kolmogorov: [{phi_bar: 0.58, strain: 10}]
