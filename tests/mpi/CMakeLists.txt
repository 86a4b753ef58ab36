# Tests of runs on several processes (label mpi). Each is started with mpirun --oversubscribe (CI
# runs 2-4 processes on 2 cores); OMPI_ALLOW_RUN_AS_ROOT* let mpirun run as root (CI does).
set(SLAGDEM_MPIRUN ${MPIEXEC_EXECUTABLE} --oversubscribe)
set(SLAGDEM_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_executable(test_mpi_contacts test_mpi_contacts.cpp)
target_link_libraries(test_mpi_contacts PRIVATE slagdem_core GTest::gtest)
foreach(np 1 2 3 4)
  add_test(NAME mpi_contacts_np${np} COMMAND ${SLAGDEM_MPIRUN} -np ${np} $<TARGET_FILE:test_mpi_contacts>)
  set_tests_properties(mpi_contacts_np${np} PROPERTIES ENVIRONMENT "${SLAGDEM_MPI_ENV}" LABELS mpi TIMEOUT 300 PROCESSORS ${np})
endforeach()

# Runs of the slagdem command on 1-4 processes against one (Python unittest; see test_mpi_runs.py)
foreach(group SameStart NearTheAxis BeyondTheWindow Restart Errors)
  string(TOLOWER ${group} name)
  add_test(NAME mpi_runs_${name} COMMAND ${SLAGDEM_PYTHON} -m unittest -v test_mpi_runs.${group}
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(mpi_runs_${name} PROPERTIES
    ENVIRONMENT "SLAGDEM=$<TARGET_FILE:slagdem>;SLAGDEM_SOURCE=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1;MPIRUN=${MPIEXEC_EXECUTABLE} --oversubscribe;${SLAGDEM_MPI_ENV}"
    LABELS mpi TIMEOUT 1200 PROCESSORS 2)
endforeach()
