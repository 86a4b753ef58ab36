name: sp-sw
domain:
  cylinder_radius: 0.021  # m
  z_min: 0.0
  z_max: 0.001
