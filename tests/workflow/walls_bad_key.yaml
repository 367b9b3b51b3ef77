# Added to tiny.yaml (ctest workflow_walls_bad_*): a misspelt key of a wall-bounded run.
systems:
  spheres_mup0.2:
    unseen:
      walls: [{flow: couette, phi_bar: 0.55, wall_speed: 0.02, wallspeed: 0.02}]
