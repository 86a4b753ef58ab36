# Tests of the slagdem command (Python unittest driving the built binary).
foreach(group BadInput Check SliceRuns Restart)
  add_test(NAME cli_${group}
           COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_cli.${group}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(cli_${group} PROPERTIES
    ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    LABELS cli TIMEOUT 900)
endforeach()
