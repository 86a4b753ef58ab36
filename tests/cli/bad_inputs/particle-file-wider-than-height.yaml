# bad input: a particle wider than the periodic height (the case refuses such a particles.radius)
# category: particle-file
# where: particle-file-wider-than-height.csv:2:11
# key: radius
# says: wider than the periodic height
# says: domain.z_max - domain.z_min = 0.001 m
name: bad-input-base
domain: {cylinder_radius: 0.02, z_min: 0.0, z_max: 0.001, z_boundary: periodic}
materials:
  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
  wall:     {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
interactions:
  - {pair: particle-particle, restitution: 0.9, friction: 0.3}
  - {pair: particle-wall, restitution: 0.9, friction: 0.3}
particles:
  radius: 1.0e-4
  insertion: {type: file, path: particle-file-wider-than-height.csv}
body_force: {type: swirl, omega: 200, tangential_ratio: 2.29, cutoff_radius: 0.019}
time: {dt: 1.0e-8, steps: 10}
