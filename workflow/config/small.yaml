# Reduced-scale study for a 2-core workstation (measured times in docs/reproduction/README.md):
#   snakemake --cores 2 --configfile workflow/config/small.yaml
# Frictional spheres at mu_p = 0.2 and 0.5, frictionless rods AR 1.5.
# Cost: ~2400 CPU-s of simulation at the implicit dt 2.45e-3 (measured 6.4-7e-7 CPU-s per
# sphere-step, ~1e-6 per rod member-step, one thread; ~4.3e4 steps per strain unit at the
# largest rate 0.0094), i.e. ~20 min on an idle 2-core workstation (one run per core); it was
# cut to this from ~4400 CPU-s while running, to finish on the shared machine at ~0.5 core
# (docs/reproduction/README.md; the git log of this file has each step).
# - Sinusoidal (training) boxes 10 x 40 x 10 (spheres, ~250-320 particles) and 8 x 32 x 8 (rods,
#   ~290-350 member spheres), 0.4 of the paper's Ly. kappa keeps the largest shear rate
#   2 pi kappa / Ly at 0.0094 (St < 0.01). Shear-induced migration takes ~12 strain units at
#   Ly = 40 (its time grows as Ly^2; ~8 at Ly = 32): strain 20 (spheres) and 14 (rods); MSER
#   finds and records the steady window. Denser phi_bar than listed jam in these boxes.
# - Homogeneous series: seven points (mu_p 0.2) and six (0.5) up to just below phi_J^H (~0.65
#   and ~0.595), enough for the split F1a fit (separate eta_0, phi_J for H and IH data) and
#   eta_0^IH/eta_0^H; rods six points up to 0.61 (the rod packer reaches ~0.62).
# - Held out (never in fit or collapse; phi_bar within 0.50-0.60, where issue 11 measures the
#   prediction): spheres mu_p 0.2 Kolmogorov at a phi_bar and a kappa not trained on, and a
#   two-harmonic flow; one Kolmogorov run at a new phi_bar for mu_p 0.5 and for rods.
name: small
description: >-
  Reduced-scale reproduction of Bhowmik & Ness (2025): frictional spheres at mu_p = 0.2 and
  0.5, frictionless rods of AR 1.5; homogeneous (7, 6 and 6 points up to near phi_J^H) and
  sinusoidal runs (4, 3 and 2 phi_bar, boxes 10 x 40 x 10 and 8 x 32 x 8) for the laws and
  collapses, and held-out runs (Kolmogorov at a new phi_bar, at mu_p 0.2 also a new kappa; a
  two-harmonic flow) for the predictions.
engine:
  integrator: implicit   # --integrator of the scene scripts (implicit | shardlow | explicit); the fastest correct one
  log_term: false        # squeeze-only lubrication, as in the README's validation runs
  threads_per_run: 1     # one run per core: --cores N runs N simulations at once
  seed: 1
  dt_estimate: {explicit: 2.0e-4, implicit: 4.89e-3, shardlow: 1.22e-3}  # run-time estimates only (this study ran at 2.45e-3, rods' simple shear at 4.89e-3)
  seconds_per_particle_step: 7.0e-7   # measured here (one thread), for the run-time estimates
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
  closure: auto
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.53, 0.555, 0.575, 0.59, 0.60, 0.61], n: 150, aspect: [1, 2, 1], shear_rate: 0.01, strain: 5.0}
    # phi_bar 0.61 shear-jams here (no flow after strain 4; see docs/reproduction/README.md)
    inhomogeneous: {phi_bar: [0.50, 0.55, 0.59, 0.60], box: [10, 40, 10], kappa: 0.06, strain: 20}
    unseen:
      kolmogorov: [{phi_bar: 0.54, kappa: 0.045, strain: 12}]
      two_harmonic: [{phi_bar: 0.575, kappa1: 0.044, kappa2: 0.008, strain: 12}]
  spheres_mup0.5:
    particles: spheres
    mu_p: 0.5
    # phi 0.585 is at jamming here (P ~20, J ~5e-4) and blew up (overlap 0.1a'): left out
    homogeneous: {phi: [0.48, 0.51, 0.535, 0.55, 0.565, 0.575], n: 150, aspect: [1, 2, 1], shear_rate: 0.01, strain: 5.0}
    # phi_bar 0.59 and 0.62 shear-jam at mu_p 0.5 (u_x uniform, P constant; see
    # docs/reproduction/README.md), so the series stops at 0.57
    inhomogeneous: {phi_bar: [0.50, 0.55, 0.57], box: [10, 40, 10], kappa: 0.06, strain: 20}
    unseen:
      kolmogorov: [{phi_bar: 0.54, strain: 12}]
  rods_ar1.5:
    particles: rods
    aspect_ratio: 1.5
    mu_p: 0.0
    delta: 0.6
    # Rods in simple shear blew up with engine c253d04 (and 47d44cd) at every dt tried, an
    # engine bug at the Lees-Edwards boundary fixed in eaad26f; the homogeneous rod runs were
    # made after it, at the engine's automatic implicit dt (4.89e-3 since 47d44cd).
    homogeneous: {phi: [0.50, 0.54, 0.57, 0.59, 0.60, 0.61], n: 80, aspect: [1, 2, 1], shear_rate: 0.01, strain: 3.0}
    inhomogeneous: {phi_bar: [0.56, 0.61], box: [8, 32, 8], kappa: 0.048, strain: 14}
    unseen:
      kolmogorov: [{phi_bar: 0.58, strain: 8}]
