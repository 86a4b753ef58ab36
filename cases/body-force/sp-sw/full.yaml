# SP-SW body-force regime of the reference study, full case
# (the study's setup: 60,500 particles in a 10 mm periodic height).
# See README.md in this folder for the physics and the reading choices.
name: sp-sw-full
domain:
  cylinder_radius: 0.02        # m
  z_min: 0.0                   # m
  z_max: 0.01                # m, periodic height
  z_boundary: periodic
materials:
  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
  wall:     {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
wall_material: wall
interactions:
  # particle-particle rolling friction is off: the study did not use it in any result
  - {pair: particle-particle, restitution: 0.1, friction: 5000.0, rolling_friction: 0.0, cohesion_energy_density: 1.0e5}
  - {pair: particle-wall,     restitution: 0.1, friction: 5000.0, rolling_friction: 5000.0, cohesion_energy_density: 1.0e5}
models: {normal: hertz, tangential: history, rolling: cdt_noreverse, cohesion: sjkr}   # see README.md: measured time-step study
particles:
  count: 60500
  radius: 1.0e-4               # m
  material: particle
  insertion:
    type: random_cylinder
    radius: 0.005              # m, R_ins
    seed: 1
body_force: {type: swirl, omega: 200, tangential_ratio: 2.29, cutoff_radius: 0.019}   # t* = 2.0e-4 s
time: {dt: 1.0e-8, end_tstar: 100}
output: {energy_every: 1000, frame_every_tstar: 10, checkpoint_every_tstar: 10}
neighbor: {skin: 5.0e-5, sort_every: 20}
