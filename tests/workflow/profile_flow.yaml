# Dry-run check (ctest workflow_profile_flow): held-out runs in their own box, one driven by a
# tabulated U(y) file (unseen: profile), one Kolmogorov, one two-harmonic.
name: profile_flow
engine:
  integrator: null
  threads_per_run: 1
  seed: 1
analysis: {bin_width: 1.0, delta: 0.1, bootstrap: 5}
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50, 0.56], n: 100, aspect: [1, 2, 1], shear_rate: 0.01, strain: 0.2}
    inhomogeneous: {phi_bar: [0.55], box: [8, 16, 8], kappa: 0.024, strain: 0.3}
    unseen:
      profile:
        - {phi_bar: 0.55, profile: docs/reproduction/relations/U_three_harmonic_Ly60.csv,
           box: [8, 60, 8], strain: 0.3, predict_nbins: 30}
      kolmogorov:
        - {phi_bar: 0.55, kappa: 0.03, box: [8, 24, 8], strain: 0.3}
      two_harmonic:
        - {phi_bar: 0.55, kappa1: 0.02, kappa2: 0.005, box: [8, 24, 8], strain: 0.3}
