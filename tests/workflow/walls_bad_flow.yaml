# Added to tiny.yaml (ctest workflow_walls_bad_*): a flow between walls that is not one.
systems:
  spheres_mup0.2:
    unseen:
      walls: [{flow: pipe, phi_bar: 0.55, u_max: 0.03}]
