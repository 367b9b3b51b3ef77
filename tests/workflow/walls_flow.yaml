# Dry-run check (ctest workflow_walls_flow): held-out runs between walls (unseen: walls), a
# plane Couette whose gap sets the box height and a channel in the training box.
name: walls_flow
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
      walls:
        - {flow: couette, phi_bar: 0.5, wall_speed: 0.02, gap: 20, wall_thickness: 5, strain: 1}
        - {flow: channel, phi_bar: 0.52, u_max: 0.03, predict_nbins: 4}
