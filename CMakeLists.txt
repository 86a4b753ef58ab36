cmake_minimum_required(VERSION 3.20)
project(slagdem VERSION 0.1.0 LANGUAGES CXX)

# ccache, when installed, caches compilations; paths below the source folder are hashed relative to
# it, so a second checkout (another clone, the README-commands test's copy) reuses the first's
# objects. -DSLAGDEM_CCACHE=OFF, or a CMAKE_CXX_COMPILER_LAUNCHER of one's own, turns it off.
option(SLAGDEM_CCACHE "Compile through ccache when it is installed" ON)
find_program(SLAGDEM_CCACHE_PROGRAM ccache)
if(SLAGDEM_CCACHE AND SLAGDEM_CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${SLAGDEM_CCACHE_PROGRAM})
endif()

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# `cmake --install build --prefix P`: P/bin/slagdem, P/bin/slagdemFoam (with the OpenFOAM part),
# P/bin/slagdem-foam (OpenFOAM's utilities with their environment), the figure scripts in
# P/share/slagdem/tools; installed programs keep the library paths they were linked with
include(GNUInstallDirs)
set(CMAKE_INSTALL_RPATH_USE_LINK_PATH TRUE)

option(SLAGDEM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SLAGDEM_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(SLAGDEM_MPI "Build with MPI (Open MPI) for runs on several processes (mpirun -np K slagdem run ...); used when found" ON)
option(SLAGDEM_NATIVE "Compile for the build machine's CPU (-march=native)" OFF)
option(SLAGDEM_FUZZ "Build the libFuzzer targets in fuzz/ (clang++ only; everything is built with -fsanitize=fuzzer-no-link,address,undefined)" OFF)
option(SLAGDEM_FUZZ_TESTS "Register the bounded fuzz runs as tests (they build fuzz/ with clang++ in a folder of their own)" ON)
set(SLAGDEM_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz target runs in the tests")

if(SLAGDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SLAGDEM_FUZZ needs clang++ (configure with -DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Debian's python with matplotlib, numpy and vtk (never a user's virtualenv)
set(SLAGDEM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib, numpy and vtk")

# MPI for the domain decomposition (dem/slagdem/parallel/): built in when found, else one process only
set(SLAGDEM_WITH_MPI OFF)
if(SLAGDEM_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(SLAGDEM_WITH_MPI ON)
    message(STATUS "slagdem: MPI found (${MPIEXEC_EXECUTABLE}): runs on several processes are built in")
  else()
    message(WARNING "slagdem: MPI not found: slagdem is built for one process only (install libopenmpi-dev "
                    "openmpi-bin, tools/install-deps.sh, or configure with -DSLAGDEM_MPI=OFF to silence this)")
  endif()
endif()

add_subdirectory(dem)
add_subdirectory(coupling)

# the OpenFOAM gas solver, built only when OpenFOAM's headers are prepared (cmake/SlagdemOpenFOAM.cmake)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(SlagdemOpenFOAM)
if(SLAGDEM_WITH_OPENFOAM)
  add_subdirectory(coupling/openfoam)
  add_subdirectory(solver)
endif()

if(SLAGDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SLAGDEM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(SLAGDEM_FUZZ)
  add_subdirectory(fuzz)
endif()
