# Tests of the slagdem command (Python unittest driving the built binary).
foreach(group BadInput Check SliceRuns Restart
        ExactRestart.test_nsp_nsw ExactRestart.test_nsp_sw ExactRestart.test_sp_nsw ExactRestart.test_sp_sw CrashSafety PhysicalFaults StepLimit
        Matching)
  string(REPLACE ".test_" "_" name ${group})
  add_test(NAME cli_${name}
           COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_cli.${group}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(cli_${name} PROPERTIES
    ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    LABELS cli TIMEOUT 900)
endforeach()

# the catalogue of bad inputs: one test per entry (bad_inputs/*.yaml), and one that the catalogue
# covers every category of bad input
set(_env "SLAGDEM=$<TARGET_FILE:slagdem>;PYTHONDONTWRITEBYTECODE=1")
file(GLOB _bad_inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*.yaml)
foreach(entry ${_bad_inputs})
  get_filename_component(name ${entry} NAME_WE)
  add_test(NAME bad_input_${name} COMMAND ${SLAGDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.py ${entry})
  set_tests_properties(bad_input_${name} PROPERTIES ENVIRONMENT "${_env}" LABELS "cli;bad_input" TIMEOUT 300)
endforeach()
add_test(NAME bad_input_catalogue
         COMMAND ${SLAGDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bad_input.py --catalogue ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs)
set_tests_properties(bad_input_catalogue PROPERTIES ENVIRONMENT "${_env}" LABELS "cli;bad_input")

# docs/case-keys.md is what `slagdem keys` prints from the key table (regenerate: target case-keys-doc)
add_test(NAME cli_case_keys_doc
         COMMAND ${CMAKE_COMMAND} -DSLAGDEM=$<TARGET_FILE:slagdem> -DDOC=${PROJECT_SOURCE_DIR}/docs/case-keys.md
                 -P ${PROJECT_SOURCE_DIR}/cmake/CaseKeysDoc.cmake)
set_tests_properties(cli_case_keys_doc PROPERTIES LABELS cli)

# the VTK read-back check itself: valid files pass, broken ones are rejected
set(_vtk ${PROJECT_SOURCE_DIR}/tools/plots/test_data/vtk)
add_test(NAME vtk_check_accepts_valid
         COMMAND ${SLAGDEM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plots/check_vtk.py ${_vtk}/particles.pvd --expect-count 5)
foreach(bad broken_missing_file.pvd broken_nan.vtp broken_no_omega.vtp broken_truncated.vtp broken_truncated_binary.vtp)
  add_test(NAME vtk_check_rejects_${bad}
           COMMAND ${SLAGDEM_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plots/check_vtk.py ${_vtk}/${bad})
  # passes only on check_vtk.py's own rejection line (a crash of the script would not match)
  set_tests_properties(vtk_check_rejects_${bad} PROPERTIES PASS_REGULAR_EXPRESSION "(^|\n)FAIL ")
endforeach()

# the exact restart of each regime's slice case on two processes (mpirun --oversubscribe, as the
# tests in tests/mpi/; as root, mpirun also needs OMPI_ALLOW_RUN_AS_ROOT*)
if(SLAGDEM_WITH_MPI)
  foreach(regime nsp_nsw nsp_sw sp_nsw sp_sw)
    add_test(NAME cli_ExactRestartOnTwo_${regime}
             COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_cli.ExactRestartOnTwo.test_${regime}
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(cli_ExactRestartOnTwo_${regime} PROPERTIES
      ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;MPIRUN=${MPIEXEC_EXECUTABLE} --oversubscribe;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
      LABELS "cli;mpi" TIMEOUT 900 PROCESSORS 2)
  endforeach()
endif()

# the reproduction's committed rows of points finished on another machine (run.sh)
add_test(NAME cli_CommittedRows COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_committed_rows
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli_CommittedRows PROPERTIES
  ENVIRONMENT "SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1" LABELS cli TIMEOUT 120)

# `slagdem sweep`: naming, sweep.csv, resuming, refusal of changed points, bad sweep files
add_test(NAME cli_Sweep COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_sweep
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli_Sweep PROPERTIES
  ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
  LABELS cli TIMEOUT 900)

# the reproduction report made again from the committed results and states alone (a fresh clone's)
add_test(NAME cli_ReproductionReport COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_reproduction_report
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(cli_ReproductionReport PROPERTIES
  ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
  LABELS cli TIMEOUT 600)
