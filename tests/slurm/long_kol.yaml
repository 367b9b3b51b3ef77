# On top of workflow/config/tiny.yaml for the SLURM test (run_slurm.sh): the held-out
# Kolmogorov run (KOL_phi0.570_k0.020, both seeds) goes to strain 5 instead of tiny's 0.3,
# some 10 s instead of one, with a checkpoint every 0.1 strain, so that it can be cancelled
# with scancel after its first checkpoint and well before its end. A held-out run and not a
# training run: only its prediction depends on it, the fit and the collapse are tiny's.
systems:
  spheres_mup0.2:
    unseen:
      kolmogorov: [{phi_bar: 0.57, kappa: 0.02, strain: 5}]
