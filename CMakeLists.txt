# jkrflow: adhesive particles in turbulent flow — LAMMPS plugin, CFD coupler, OpenFOAM solver.
cmake_minimum_required(VERSION 3.16)
project(jkrflow VERSION 0.1.0 LANGUAGES C CXX)

if(CMAKE_SOURCE_DIR STREQUAL CMAKE_BINARY_DIR)
  message(FATAL_ERROR "jkrflow: build out of source, e.g. 'cmake -S . -B build'")
endif()
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)

option(JKRFLOW_BUILD_OPENFOAM "Build the OpenFOAM solver lesDemFoam" ON)
option(JKRFLOW_BUILD_TESTS "Build the test suite" ON)

set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI REQUIRED COMPONENTS C CXX)

include(JkrflowLammps)     # LAMMPS_SOURCE_DIR, LAMMPS_EXECUTABLE, target lammps_headers
if(JKRFLOW_BUILD_OPENFOAM)
  include(JkrflowOpenFOAM) # function jkrflow_add_openfoam_executable()
endif()

add_subdirectory(cfd-coupler)
add_subdirectory(lammps-plugin)

if(JKRFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
