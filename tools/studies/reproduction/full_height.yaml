# The study's own case: 60,500 particles in the full 10 mm height, NSP-NSW and SP-SW, to t/t* = 150,
# each on 2 processes (--mpi 2); periodic in z as shipped, and with plane walls at z = 0 and 10 mm of
# the particle-wall material (the study's cylinder has two bases). Compared with the slices' seed spread
# (seed_spread.yaml): are the full case's K* curves inside it?
#   tools/studies/reproduction/run.sh full_height --mpi 2 -j 1
name: full-height
axes:
  - {key: domain.z_boundary, name: z, values: [periodic, walls]}
  - key: case
    values:
      - ../../../cases/body-force/nsp-nsw/full.yaml
      - ../../../cases/body-force/sp-sw/full.yaml
set: {time.end_tstar: 150}
reference: {case: nsp-nsw-full}
k_star_at: [36, 48, 60, 80, 100, 150]
