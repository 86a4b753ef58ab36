# SP-SW as the study ran it: the sticky wall's `cdt` rolling at dt = 1e-10 s, against `cdt` at 1e-8 s
# and the shipped `cdt_noreverse` at 1e-8 s. At 1e-10 s the slice (6050 particles) to t/t* = 150 costs
# 1.8e12 particle-steps, hours to days here, so this reading runs a thinner periodic sub-slice: half
# the slice's height (0.5 mm = 2.5 particle diameters, periodic), half its particles (3025, the same
# density), to t/t* = 60 (the arrival at the wall, the first maximum of K and the first layer).
# energy_every keeps one energy row per 1e-5 s at every dt. The shipped reading at full slice height
# is the seed_spread study's SP-SW; `cdt_noreverse` at 1e-8 s on the sub-slice says how far the
# sub-slice is from it.
#   tools/studies/reproduction/run.sh sticky_dt
name: sticky-dt
axes:
  - {key: particles.insertion.seed, name: seed, values: [1]}
  - {key: models.rolling, name: rolling, values: [cdt_noreverse, cdt, cdt]}
  - {key: time.dt, name: dt, values: [1.0e-8, 1.0e-8, 1.0e-10]}
  - {key: output.energy_every, name: energy_every, values: [1000, 1000, 100000], replicate: false}
zip: [[rolling, dt, energy_every]]
base: ../../../cases/body-force/sp-sw/slice.yaml
set: {time.end_tstar: 60, domain.z_max: 0.0005, particles.count: 3025}
k_star_at: [36, 48, 60]
