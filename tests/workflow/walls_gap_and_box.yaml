# Added to tiny.yaml (ctest workflow_walls_bad_*): a gap that contradicts the box's Ly.
systems:
  spheres_mup0.2:
    unseen:
      walls: [{flow: couette, phi_bar: 0.55, wall_speed: 0.02, gap: 12, box: [8, 30, 8]}]
