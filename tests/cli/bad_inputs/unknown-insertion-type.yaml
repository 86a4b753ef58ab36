# bad input: an insertion that does not exist
# category: insertion
# where: case:here
# key: particles.insertion.type
# says: unknown value 'random_box'
# says: valid: random_cylinder, lattice, file
name: bad-input-base
domain: {cylinder_radius: 0.02, z_min: 0.0, z_max: 0.001, z_boundary: periodic}
materials:
  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
  wall:     {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
interactions:
  - {pair: particle-particle, restitution: 0.9, friction: 0.3}
  - {pair: particle-wall, restitution: 0.9, friction: 0.3}
particles:
  count: 10
  radius: 1.0e-4
  insertion: {type: random_box, radius: 0.005, seed: 1}   # <-- here
body_force: {type: swirl, omega: 200, tangential_ratio: 2.29, cutoff_radius: 0.019}
time: {dt: 1.0e-8, steps: 10}
