# Added to tiny.yaml (ctest workflow_walls_bad_*): a channel without its centre-line speed.
systems:
  spheres_mup0.2:
    unseen:
      walls: [{flow: channel, phi_bar: 0.55, box: [8, 20, 8]}]
