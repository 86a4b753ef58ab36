# LIGGGHTS 3.8 cross-check (tools/liggghts/README.md): slagdem and LIGGGHTS run the same state of
# 2000-4000 particles near the wall with the study's coefficients of each regime. A check passes when
#  - the translational and rotational kinetic energies agree to 1e-6 (relative) every 10th step;
#  - every particle, matched by id, agrees every --state-every steps and at the last step: position
#    to 1e-6 particle radii, velocity to 1e-6 of the largest speed, spin to 1e-6 of the largest spin;
#  - the numbers of particle-particle and particle-wall contacts are equal every 10th step;
#  - both programs have the same energy rows, contact samples, particle states and particles.
# Needs /usr/bin/liggghts (Debian package `liggghts`, installed by tools/install-deps.sh); fails without it.
#
#   ctest -L '^liggghts$'          all ten checks
#
# Two checks per window:
#  liggghts_crosscheck_<name>          slagdem's `history_liggghts` against LIGGGHTS as the study ran it
#                                      (list rebuilt when a particle has moved skin/2).
#  liggghts_crosscheck_<name>_history  slagdem's default `history` (the shear starts from zero at every
#                                      contact) against LIGGGHTS rebuilding its neighbour list every step.
#    In every window below some pair separates and touches again before LIGGGHTS's next rebuild
#    (slagdem `history` and `history_liggghts` part at the step given in the table), and LIGGGHTS 3.8
#    then restarts that contact from the old shear, so `history` cannot match LIGGGHTS as the study
#    ran it. With a rebuild every step LIGGGHTS drops a separated pair's shear before it can touch
#    again, i.e. it runs the `history` rule: this check shows that `history` is LIGGGHTS's tangential
#    force with that one difference. (In these windows the two slagdem models differ by 3e-4 to 3e-3
#    of the largest spin, 250 to 2700 times the tolerance, so the check tells them apart.)
#
# Windows: each ends before round-off-sized differences grow past 1/12 of the per-particle tolerance
# (`crosscheck.py --floor 1e-15`: slagdem against slagdem started from the state with every position,
# velocity and spin multiplied by 1 + 1e-15 g). The sticky-wall regimes turn chaotic soon after
# (their spins flip every step in the mu_r = 5e3 wall contacts; the floor passes 1e-6 at step ~1100 in
# nsp-sw, ~1400-1950 in sp-sw-epsd2, 4500-4800 in sp-sw), so their windows are short. SP-SW runs at 1e-9 s because at 1e-8 s the cdt torque with
# mu_r = 5e3 makes both programs blow up after ~1100 steps (see cases/body-force/sp-sw/README.md);
# SP-SW is also checked with epsd2 at 1e-8 s.
find_program(SLAGDEM_LIGGGHTS liggghts PATHS /usr/bin)

set(_xc ${PROJECT_SOURCE_DIR}/tools/liggghts/crosscheck.py)
# name, regime, particles, dt, compare every, rolling model, steps and particle-state interval of the
# history_liggghts check, steps and particle-state interval of the history check. The first step at
# which slagdem's `history` and `history_liggghts` differ (a re-contact before a rebuild) is in (a, b]:
#   nsp-nsw (2000, 2500]   nsp-sw (600, 700]   sp-nsw (500, 1000]   sp-sw (3600, 3900]
#   sp-sw-epsd2 (300, 450]
set(_xc_windows
    "nsp-nsw     nsp-nsw 2000 1e-8 10 cdt   10000 1000 5000 500"
    "nsp-sw      nsp-sw  4000 1e-8 10 cdt    1000  100 1000 100"
    "sp-nsw      sp-nsw  2000 1e-8 10 cdt   10000 1000 5000 500"
    "sp-sw       sp-sw   4000 1e-9 10 cdt    4500  500 4500 500"
    "sp-sw-epsd2 sp-sw   4000 1e-8 10 epsd2  1200  200 1200 200")

foreach(_w IN LISTS _xc_windows)
  string(REGEX REPLACE " +" ";" _w "${_w}")  # the columns above are aligned with runs of spaces
  list(GET _w 0 _name)
  list(GET _w 1 _regime)
  list(GET _w 2 _n)
  list(GET _w 3 _dt)
  list(GET _w 4 _every)
  list(GET _w 5 _rolling)
  list(GET _w 6 _steps)
  list(GET _w 7 _state)
  list(GET _w 8 _steps_history)
  list(GET _w 9 _state_history)
  set(_common --regime ${_regime} --slagdem $<TARGET_FILE:slagdem> --n ${_n} --dt ${_dt} --thermo ${_every}
              --rolling ${_rolling} --tol 1e-6 --tol-x 1e-6 --tol-v 1e-6 --tol-w 1e-6 --liggghts ${SLAGDEM_LIGGGHTS})

  add_test(NAME liggghts_crosscheck_${_name}
           COMMAND ${SLAGDEM_PYTHON} ${_xc} ${_common} --steps ${_steps} --state-every ${_state}
                   --tangential history_liggghts --workdir ${CMAKE_CURRENT_BINARY_DIR}/crosscheck-${_name})
  set_tests_properties(liggghts_crosscheck_${_name} PROPERTIES LABELS liggghts TIMEOUT 600)

  add_test(NAME liggghts_crosscheck_${_name}_history
           COMMAND ${SLAGDEM_PYTHON} ${_xc} ${_common} --steps ${_steps_history} --state-every ${_state_history}
                   --tangential history --rebuild-every-step
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/crosscheck-${_name}-history)
  set_tests_properties(liggghts_crosscheck_${_name}_history PROPERTIES LABELS liggghts TIMEOUT 600)
endforeach()
