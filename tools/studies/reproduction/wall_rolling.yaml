# Reading of the non-sticky wall's rolling friction. The study's LIGGGHTS deck names `rolling_friction
# cdt` in its wall fix (mu_r = 0.3 particle-wall, as shipped); a wall fix that names fewer models than
# the pair style has no rolling friction at the wall in LIGGGHTS 3.x, which is mu_r = 0. After the first
# impacts the wall's tangential and rolling friction is what takes NSP-NSW's kinetic energy, so this
# reading may move statement 2 (a later, higher maximum of K). Non-sticky walls only (the sticky
# walls' mu_r = 5e3 is the study's stated coefficient). Three seeds per point (the seed axis first:
# every seed-1 point runs first), to t/t* = 150; K_ref is the NSP-NSW run of the same mu_r and seed.
#   build/dem/slagdem sweep tools/studies/reproduction/wall_rolling.yaml --out runs/reproduction/wall_rolling
name: wall-rolling
axes:
  - {key: particles.insertion.seed, name: seed, values: [1, 2, 3]}
  - key: case
    values:
      - ../../../cases/body-force/nsp-nsw/slice.yaml
      - ../../../cases/body-force/sp-nsw/slice.yaml
  - {key: interactions.particle-wall.rolling_friction, name: mu_r_pw, values: [0.3, 0.0]}
set: {time.end_tstar: 150}
reference: {case: nsp-nsw-slice}
k_star_at: [36, 48, 60, 80, 100, 150]
