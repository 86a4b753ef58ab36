# bad input: an infinite swirl rate given with --set
# category: out-of-range
# command: run {case} --out {out} --quiet --set body_force.omega=inf
# where: --set
# key: body_force.omega
# says: 'inf' is not a finite number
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
  insertion: {type: random_cylinder, radius: 0.005, seed: 1}
body_force: {type: swirl, omega: 200, tangential_ratio: 2.29, cutoff_radius: 0.019}
time: {dt: 1.0e-8, steps: 10}
