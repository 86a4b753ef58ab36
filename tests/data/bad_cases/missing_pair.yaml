# the particle-wall pair is missing from the interactions list (line 5)
materials:
  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
  wall:     {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
interactions:
  - {pair: particle-particle, restitution: 0.9, friction: 0.3}
particles: {count: 100, radius: 1.0e-4}
time: {steps: 10}
