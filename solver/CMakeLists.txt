# slagdemFoam, the OpenFOAM v1912 gas solver (C++17: OpenFOAM's headers do not compile as C++20).
add_executable(slagdemFoam
  slagdemFoam/slagdemFoam.C
  slagdemFoam/couplingProperties.C
  slagdemFoam/swirlDrive.C)
set_source_files_properties(slagdemFoam/slagdemFoam.C slagdemFoam/couplingProperties.C
  slagdemFoam/swirlDrive.C PROPERTIES LANGUAGE CXX)
target_include_directories(slagdemFoam PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/slagdemFoam)
target_link_libraries(slagdemFoam PRIVATE slagdem::openfoam slagdem_coupling_openfoam slagdem::dem_bridge)
set_target_properties(slagdemFoam PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF)
target_compile_options(slagdemFoam PRIVATE -Wall -Wextra -Wno-unused-parameter)
