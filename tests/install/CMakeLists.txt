# `cmake --install` into a fresh prefix, then the programs called by name from outside the repository
# (label install). The coupled test runs only when the gas solver is built.
set(_groups Install.test_slagdem_by_name)
if(SLAGDEM_WITH_OPENFOAM)
  list(APPEND _groups Install.test_coupled_case_from_another_folder)
endif()
foreach(group ${_groups})
  string(REGEX REPLACE "^Install\\.test_" "install_" name ${group})
  add_test(NAME ${name} COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_install.${group}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "CMAKE=${CMAKE_COMMAND};BUILD=${CMAKE_BINARY_DIR};SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1"
    LABELS install TIMEOUT 900)
endforeach()
