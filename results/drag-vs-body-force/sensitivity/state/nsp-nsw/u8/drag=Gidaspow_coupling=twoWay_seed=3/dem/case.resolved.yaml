# slagdem case, resolved: every key written out (SI units; t* = sqrt(l*/a*))
name: nsp-nsw-coupled-slice
domain: {cylinder_radius: 0.02, z_min: 0, z_max: 0.001, z_boundary: periodic}
materials:
  particle: {density: 1100, youngs_modulus: 3000000000, poisson_ratio: 0.37}
  wall: {density: 1100, youngs_modulus: 3000000000, poisson_ratio: 0.37}
interactions:
  - {pair: particle-particle, restitution: 0.9, friction: 0.3, rolling_friction: 0, cohesion_energy_density: 100000}
  - {pair: particle-wall, restitution: 0.9, friction: 0.3, rolling_friction: 0.3, cohesion_energy_density: 100000}
models: {normal: hertz, tangential: history, rolling: cdt, cohesion: sjkr}
particles:
  count: 6050
  radius: 0.0001
  material: particle
  insertion: {type: random_cylinder, radius: 0.005, seed: 3, max_attempts_per_particle: 1000000}
wall_material: wall
body_force: {type: none, omega: 200, tangential_ratio: 2.29, cutoff_radius: 0.019}
time: {dt: 1e-08, steps: 9000000, t_star: 0.00019998400191974404}
output: {energy_every: 1000, frame_every_tstar: 0, checkpoint_every_tstar: 0}
neighbor: {skin: 5e-05, sort_every: 20}
guards: {max_overlap_fraction: 0.5}
