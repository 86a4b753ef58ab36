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
# installed: the solver in libexec, called by name through bin/slagdemFoam, which gives it the
# environment OpenFOAM's run time needs (WM_PROJECT_DIR, FOAM_ETC); bin/slagdem-foam does the same
# for OpenFOAM's utilities (slagdem-foam foamToVTK, slagdem-foam foamDictionary ...)
install(TARGETS slagdemFoam RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/slagdem)
install(PROGRAMS ${CMAKE_CURRENT_SOURCE_DIR}/bin/slagdemFoam ${CMAKE_CURRENT_SOURCE_DIR}/bin/slagdem-foam
        DESTINATION ${CMAKE_INSTALL_BINDIR})
