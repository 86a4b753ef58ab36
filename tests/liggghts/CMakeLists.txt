# LIGGGHTS 3.8 cross-check (tools/liggghts/README.md): slagdem and LIGGGHTS run the same state of
# 2000 particles near the wall with the study's coefficients of each regime; their translational and
# rotational kinetic energies must agree to 1e-6 (relative) at every 10th step of the window.
# Needs /usr/bin/liggghts (Debian package `liggghts`, installed by tools/install-deps.sh); fails without it.
#
#   ctest -L '^liggghts$'          the four checks against LIGGGHTS as the study ran it
#
# With -DSLAGDEM_LIGGGHTS_DIAGNOSTIC=ON four more, label liggghts_rebuild: LIGGGHTS rebuilds its
# neighbour list every step, so a pair that separates and touches again starts from zero shear
# (LIGGGHTS 3.8 otherwise keeps the old shear until its next rebuild; see the README).
option(SLAGDEM_LIGGGHTS_DIAGNOSTIC "Also register the LIGGGHTS cross-checks with a rebuild every step" OFF)
find_program(SLAGDEM_LIGGGHTS liggghts PATHS /usr/bin)

set(_xc ${PROJECT_SOURCE_DIR}/tools/liggghts/crosscheck.py)
# name, regime, steps of the reference check, steps of the diagnostic check, particles, dt, compare
# every, rolling model.
# The sticky-wall windows are short because those runs turn chaotic (round-off grows x3 per step
# in the spinning wall contacts: two LIGGGHTS runs 1e-15 apart part by 1e-6 after ~2400 steps);
# SP-SW runs at 1e-9 s because at 1e-8 s the cdt torque with mu_r = 5e3 makes both programs blow up
# after ~1100 steps (see cases/body-force/sp-sw/README.md).
# SP-SW is checked twice: with cdt at 1e-9 s (a short window: 223 pair and 31 wall contacts before the
# spinning wall contacts turn chaotic) and with epsd2 at 1e-8 s (1202 pair and 1078 wall contacts).
set(_xc_windows
    "nsp-nsw nsp-nsw 10000 5000 2000 1e-8 10 cdt"
    "nsp-sw nsp-sw 2000 2000 4000 1e-8 10 cdt"
    "sp-nsw sp-nsw 10000 5000 2000 1e-8 10 cdt"
    "sp-sw sp-sw 6000 6000 4000 1e-9 10 cdt"
    "sp-sw-epsd2 sp-sw 3000 3000 4000 1e-8 10 epsd2")

foreach(_w IN LISTS _xc_windows)
  separate_arguments(_w)
  list(GET _w 0 _name)
  list(GET _w 1 _regime)
  list(GET _w 2 _steps)
  list(GET _w 3 _steps_rebuild)
  list(GET _w 4 _n)
  list(GET _w 5 _dt)
  list(GET _w 6 _every)
  list(GET _w 7 _rolling)

  add_test(NAME liggghts_crosscheck_${_name}
           COMMAND ${SLAGDEM_PYTHON} ${_xc} --regime ${_regime} --slagdem $<TARGET_FILE:slagdem>
                   --steps ${_steps} --n ${_n} --dt ${_dt} --thermo ${_every} --rolling ${_rolling} --tol 1e-6 --liggghts ${SLAGDEM_LIGGGHTS}
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/crosscheck-${_name})
  set_tests_properties(liggghts_crosscheck_${_name} PROPERTIES
                       LABELS liggghts TIMEOUT 600)

  if(SLAGDEM_LIGGGHTS_DIAGNOSTIC)
    add_test(NAME liggghts_crosscheck_${_name}_rebuild
             COMMAND ${SLAGDEM_PYTHON} ${_xc} --regime ${_regime} --slagdem $<TARGET_FILE:slagdem>
                     --steps ${_steps_rebuild} --n ${_n} --dt ${_dt} --thermo ${_every} --rolling ${_rolling} --tol 1e-6 --liggghts ${SLAGDEM_LIGGGHTS}
                     --rebuild-every-step --no-count
                     --workdir ${CMAKE_CURRENT_BINARY_DIR}/crosscheck-${_name}-rebuild)
    set_tests_properties(liggghts_crosscheck_${_name}_rebuild PROPERTIES
                         LABELS liggghts_rebuild TIMEOUT 600)
  endif()
endforeach()
