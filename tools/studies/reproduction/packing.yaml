# Reading of the start: the random insertion (as shipped; LIGGGHTS's insert/pack, which the study names,
# is a random sequential insertion too) against an ordered one, `lattice`: the same count in the same
# cylinder (R_ins = 5 mm) at the same mean density, on evenly spaced layers of a triangular lattice
# that interlock (0.9 diameters apart, so that the motion is not confined to independent planes; the
# seed turns and shifts the lattice). Whether the start's disorder (clusters and gaps of the random
# placement) shapes the arrival at the wall: the first maximum of K, NSP-NSW's later rise, the layers.
# Three seeds per point (the seed axis first), to t/t* = 150; K_ref is the NSP-NSW run of the same start
# and seed.
#   tools/studies/reproduction/run.sh packing
name: packing
axes:
  - {key: particles.insertion.seed, name: seed, values: [1, 2, 3]}
  - key: case
    values:
      - ../../../cases/body-force/nsp-nsw/slice.yaml
      - ../../../cases/body-force/nsp-sw/slice.yaml
      - ../../../cases/body-force/sp-nsw/slice.yaml
      - ../../../cases/body-force/sp-sw/slice.yaml
  - {key: particles.insertion.type, name: start, values: [random_cylinder, lattice]}
set: {time.end_tstar: 150}
reference: {case: nsp-nsw-slice}
k_star_at: [36, 48, 60, 80, 100, 150]
