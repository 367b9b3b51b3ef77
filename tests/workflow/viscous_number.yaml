# Dry-run check (ctest workflow_viscous_number): a homogeneous series given as imposed viscous
# numbers (pressure-imposed, docs/pressure_control.md) beside volume-imposed points.
name: viscous_number
engine:
  integrator: null
  threads_per_run: 1
  seed: 1
analysis: {bin_width: 1.0, delta: 0.1, bootstrap: 5}
systems:
  spheres_mup0.2:
    particles: spheres
    mu_p: 0.2
    homogeneous: {phi: [0.50], viscous_number: [1.0e-2, 1.0e-3, 1.0e-4],
                  phi_start: [0.57, 0.6, 0.605], max_pressure: 10,
                  n: 100, aspect: [1, 2, 1], shear_rate: 0.01, strain: 0.2}
    inhomogeneous: {phi_bar: [0.55], box: [8, 16, 8], kappa: 0.024, strain: 0.3}
