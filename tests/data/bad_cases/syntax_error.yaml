# a ':' too many on line 5
name: syntax-error
materials:
  particle: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}
  wall: {density: 1100, youngs_modulus: 3.0e9, poisson_ratio: 0.37}: 1
