# Tests of the gas solver slagdemFoam (label openfoam), registered when the OpenFOAM part is built.
# Each group is a Python unittest class driving blockMesh, slagdemFoam and postProcess in
# build/tests/openfoam/work/ (OpenFOAM's programs need WM_PROJECT_DIR=/usr/share/openfoam).
#
#   ctest -L openfoam
foreach(group LaminarProfile SwirlDrive Exchange BadInput)
  add_test(NAME openfoam_${group}
           COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_slagdemfoam.${group}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(openfoam_${group} PROPERTIES
    ENVIRONMENT "SLAGDEM_FOAM=$<TARGET_FILE:slagdemFoam>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};SLAGDEM_WORK=${CMAKE_CURRENT_BINARY_DIR}/work;${SLAGDEM_FOAM_ENVIRONMENT};PYTHONDONTWRITEBYTECODE=1"
    LABELS openfoam TIMEOUT 600)
endforeach()

# the coupled runs (slagdemFoam + the DEM) on the quick cases of cases/coupled/
# (Parallel: the decomposed quick cases on 2 processes, when the DEM has MPI built in)
set(coupled_groups Quick VoidFraction OneWay BadDemInput Restart MomentumConservation Calibration Sensitivity)
if(SLAGDEM_WITH_MPI)
  list(APPEND coupled_groups Parallel)
endif()
foreach(group ${coupled_groups})
  add_test(NAME openfoam_coupled_${group}
           COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_coupled.${group}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(openfoam_coupled_${group} PROPERTIES
    ENVIRONMENT "SLAGDEM_FOAM=$<TARGET_FILE:slagdemFoam>;SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};SLAGDEM_WORK=${CMAKE_CURRENT_BINARY_DIR}/work;${SLAGDEM_FOAM_ENVIRONMENT};PYTHONDONTWRITEBYTECODE=1;MPIRUN=${MPIEXEC_EXECUTABLE} --oversubscribe;OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
    LABELS openfoam TIMEOUT 900)
endforeach()
if(SLAGDEM_WITH_MPI)
  set_tests_properties(openfoam_coupled_Parallel PROPERTIES PROCESSORS 2)
endif()

# tools/plots/paraview_coupled.py, when ParaView's pvpython is installed (Debian: paraview,
# python3-paraview; not among the CI packages: python3-paraview replaces python3-vtk9)
find_program(SLAGDEM_PVPYTHON pvpython)
set(_pv_ok 1)
if(SLAGDEM_PVPYTHON)
  execute_process(COMMAND ${SLAGDEM_PVPYTHON} -c "import paraview.simple" RESULT_VARIABLE _pv_ok OUTPUT_QUIET ERROR_QUIET
                  TIMEOUT 120)
endif()
if(SLAGDEM_PVPYTHON AND _pv_ok EQUAL 0)
  add_test(NAME openfoam_coupled_ParaView COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_coupled.ParaView
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(openfoam_coupled_ParaView PROPERTIES
    ENVIRONMENT "SLAGDEM_FOAM=$<TARGET_FILE:slagdemFoam>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};SLAGDEM_WORK=${CMAKE_CURRENT_BINARY_DIR}/work;${SLAGDEM_FOAM_ENVIRONMENT};PVPYTHON=${SLAGDEM_PVPYTHON};PYTHONDONTWRITEBYTECODE=1"
    LABELS openfoam TIMEOUT 600)
endif()
