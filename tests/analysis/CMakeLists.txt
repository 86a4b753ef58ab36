# End-to-end test of `slagdem analyze` / `slagdem compare` (Python unittest driving the built binary):
# two short real runs, the comparison report, its figures and the numbers behind them.
add_test(NAME analysis_compare
         COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_compare
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(analysis_compare PROPERTIES
  ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};SLAGDEM_TOOLS=${PROJECT_SOURCE_DIR}/tools;PYTHONDONTWRITEBYTECODE=1"
  LABELS "analysis" TIMEOUT 900)
