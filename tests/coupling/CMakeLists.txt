# Tests of the OpenFOAM-free coupling layer (label `coupling`). Compiled as C++17, like the
# OpenFOAM-facing code that will include the same headers, and linked against slagdem_coupling only.
function(slagdem_coupling_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE slagdem_coupling GTest::gtest GTest::gtest_main)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  gtest_discover_tests(${name} WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} DISCOVERY_TIMEOUT 60
                       PROPERTIES LABELS coupling)
endfunction()
slagdem_coupling_test(test_coupling_headers test_headers.cpp)
slagdem_coupling_test(test_drag_laws test_drag_laws.cpp)
slagdem_coupling_test(test_choices test_choices.cpp)
slagdem_coupling_test(test_void_fraction test_void_fraction.cpp)
slagdem_coupling_test(test_mesh_interpolation test_mesh_interpolation.cpp)
slagdem_coupling_test(test_relaxation test_relaxation.cpp)
slagdem_coupling_test(test_exchange test_exchange.cpp)
