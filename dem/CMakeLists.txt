# The DEM core library and the `slagdem` command. C++20, no OpenFOAM.
file(GLOB_RECURSE SLAGDEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/slagdem/*.cpp)
add_library(slagdem_core STATIC ${SLAGDEM_CORE_SOURCES})
target_include_directories(slagdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(slagdem_core PUBLIC cxx_std_20)
set_target_properties(slagdem_core PROPERTIES CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_link_libraries(slagdem_core PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(slagdem_core PRIVATE -Wall -Wextra -Wpedantic)
# where `slagdem compare` finds its plotting scripts (the environment variable SLAGDEM_TOOLS wins)
target_compile_definitions(slagdem_core PRIVATE SLAGDEM_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
if(SLAGDEM_WITH_MPI)
  target_link_libraries(slagdem_core PUBLIC MPI::MPI_CXX)
  target_compile_definitions(slagdem_core PRIVATE SLAGDEM_HAVE_MPI=1)
endif()
if(SLAGDEM_NATIVE)
  target_compile_options(slagdem_core PUBLIC -march=native)
endif()

add_executable(slagdem app/main.cpp)
target_link_libraries(slagdem PRIVATE slagdem_core CLI11::CLI11)
target_compile_options(slagdem PRIVATE -Wall -Wextra)
install(TARGETS slagdem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# the figure scripts of compare and sweep, found by an installed slagdem beside itself (tools_dir)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/tools/analysis/ DESTINATION ${CMAKE_INSTALL_DATADIR}/slagdem/tools/analysis
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
# docs/case-keys.md from the key table (`slagdem keys`); the test cli_case_keys_doc keeps it in step
add_custom_target(case-keys-doc
  COMMAND ${CMAKE_COMMAND} -DSLAGDEM=$<TARGET_FILE:slagdem> -DDOC=${PROJECT_SOURCE_DIR}/docs/case-keys.md -DUPDATE=ON
          -P ${PROJECT_SOURCE_DIR}/cmake/CaseKeysDoc.cmake
  DEPENDS slagdem VERBATIM)

# The DEM bridge for the coupled gas solver: its header (dem/slagdem/bridge/dem_bridge.hpp) is
# C++17-clean and is the only DEM header OpenFOAM-facing code sees; its implementation is part of
# slagdem_core (C++20). Linking slagdem_core only (LINK_ONLY): no C++20 flag and no dem/ include
# folder reach the code that uses it.
add_library(slagdem_dem_bridge INTERFACE)
add_library(slagdem::dem_bridge ALIAS slagdem_dem_bridge)
target_include_directories(slagdem_dem_bridge INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/slagdem/bridge)
target_link_libraries(slagdem_dem_bridge INTERFACE $<LINK_ONLY:slagdem_core>)
