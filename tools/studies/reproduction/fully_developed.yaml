# The fully developed state of the four regimes (the study's t/t* 80-2000): each slice case as
# shipped (seed 1) continued 100 t* at a time until the equilibrium detector of `slagdem analyze`
# (10 t* windows, 5 % drift and variation) finds a plateau that began at least 100 t* before the
# run's end, and to t/t* = 3000 at most; SP-NSW and NSP-NSW run to 2000 in any case (the study: SP-NSW
# not settled there; NSP-NSW met the detector's rule at t/t* = 681 with a plateau from 581, after K*
# had swung from 0.05 at 300 to 0.38 at 500, so 100 t* of plateau do not rule out another swing).
# The runs start as the seed-1 points of seed_spread.yaml (copied in, the same case), and continue
# across machines with state.sh (results/reproduction/state/fully_developed/).
#   tools/studies/reproduction/run.sh fully_developed
name: fully-developed
axes:
  - key: case
    values:
      - ../../../cases/body-force/nsp-nsw/slice.yaml
      - ../../../cases/body-force/nsp-sw/slice.yaml
      - ../../../cases/body-force/sp-nsw/slice.yaml
      - ../../../cases/body-force/sp-sw/slice.yaml
  - {key: time.end_tstar, name: end, values: [2000, 150, 2000, 150]}
  - {key: particles.insertion.seed, name: seed, values: [1]}
zip: [[case, end]]
reference: {case: nsp-nsw-slice, end: "2000"}
until_plateau: {after_tstar: 100, max_tstar: 3000, chunk_tstar: 100}
k_star_at: [36, 48, 100, 150, 200, 500, 1000, 2000]
