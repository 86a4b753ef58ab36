# end_tstar (line 10) needs t*, which a body force of type none does not define
materials:
  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
  wall:     {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
interactions:
  - {pair: particle-particle, restitution: 0.9, friction: 0.3}
  - {pair: particle-wall, restitution: 0.9, friction: 0.3}
particles: {count: 100, radius: 1.0e-4}
body_force: {type: none}
time: {dt: 1.0e-8, end_tstar: 5}
