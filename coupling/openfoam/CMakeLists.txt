# coupling/openfoam/: the coupling layer on an OpenFOAM fvMesh (mesh adapter, field transfer).
# C++17 with OpenFOAM's flags (slagdem::openfoam); built only with the OpenFOAM part.
add_library(slagdem_coupling_openfoam STATIC foamCellMesh.C foamExchange.C)
set_source_files_properties(foamCellMesh.C foamExchange.C PROPERTIES LANGUAGE CXX)
target_include_directories(slagdem_coupling_openfoam PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(slagdem_coupling_openfoam PUBLIC slagdem::openfoam slagdem_coupling)
set_target_properties(slagdem_coupling_openfoam PROPERTIES CXX_STANDARD 17 CXX_EXTENSIONS OFF
  POSITION_INDEPENDENT_CODE ON)
target_compile_options(slagdem_coupling_openfoam PRIVATE -Wall -Wextra -Wno-unused-parameter)
