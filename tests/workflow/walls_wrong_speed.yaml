# Added to tiny.yaml (ctest workflow_walls_bad_*): a channel given a wall speed.
systems:
  spheres_mup0.2:
    unseen:
      walls: [{flow: channel, phi_bar: 0.55, u_max: 0.03, wall_speed: 0.02}]
