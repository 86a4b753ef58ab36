# Every command block of the README, docs/ and the case READMEs run as written in a fresh copy of
# the checkout (tests/docs/run_readme_commands.py; shortened only by SLAGDEM_MAX_STEPS). The READMEs
# use the gas solver and mpirun, so it is registered when both are built (tools/test.sh builds both).
if(SLAGDEM_WITH_OPENFOAM AND SLAGDEM_WITH_MPI)
  add_test(NAME docs_ReadmeCommands
           COMMAND ${SLAGDEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/run_readme_commands.py --source ${PROJECT_SOURCE_DIR}
                   --work ${CMAKE_BINARY_DIR}/readme-commands)
  set_tests_properties(docs_ReadmeCommands PROPERTIES LABELS docs TIMEOUT 3600
                       ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1")
endif()

# docs/outputs.md against what slagdem writes (files, CSV columns, frame arrays, summary.json keys)
add_test(NAME docs_OutputsReference COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_outputs_doc
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(docs_OutputsReference PROPERTIES LABELS docs TIMEOUT 600
  ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};SLAGDEM_WITH_MPI=$<IF:$<BOOL:${SLAGDEM_WITH_MPI}>,ON,OFF>;PYTHONDONTWRITEBYTECODE=1")
