# Reading of the insertion radius R_ins. The study gives 60,500 spheres in R_ins = 5 mm (they fill
# 32 % of that cylinder; the slice holds 6,050 of them in its 1 mm) and a formula for R_ins that drops
# a factor 3. Taken as printed it gives R_ins = 5 mm x sqrt(3) = 8.66 mm (the spheres fill 10.8 %) or
# 5 mm / sqrt(3) = 2.89 mm (97 %: more than any packing holds; `slagdem check` refuses it, so it is
# not a point here). And 6 mm: a particle released at rest at rho = 5.9 mm reaches the wall at 36.4 t*,
# the study's time of the first maximum (tools/studies/reproduction/single_particle.py) -- chosen to
# match statement 1, so it is evidence only for the others. Three seeds per point (the seed axis
# first: every seed-1 point runs first), to t/t* = 150; K_ref is the NSP-NSW run of the same R_ins
# and seed.
#   build/dem/slagdem sweep tools/studies/reproduction/insertion.yaml --out runs/reproduction/insertion
name: insertion
axes:
  - {key: particles.insertion.seed, name: seed, values: [1, 2, 3]}
  - key: case
    values:
      - ../../../cases/body-force/nsp-nsw/slice.yaml
      - ../../../cases/body-force/nsp-sw/slice.yaml
      - ../../../cases/body-force/sp-nsw/slice.yaml
      - ../../../cases/body-force/sp-sw/slice.yaml
  - {key: particles.insertion.radius, name: R_ins, values: [0.005, 0.00866, 0.006]}
set: {time.end_tstar: 150}
reference: {case: nsp-nsw-slice}
k_star_at: [36, 48, 60, 80, 100, 150]
