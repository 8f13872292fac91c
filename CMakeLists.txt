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
  include(JkrflowOpenFOAM) # functions jkrflow_add_openfoam_library() and jkrflow_add_openfoam_executable()
endif()

add_subdirectory(cfd-coupler)
add_subdirectory(lammps-plugin)

if(JKRFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# build/env.sh: one `source` puts the tools in reach of a shell (README.md): lmp, lesDemFoam and
# jkrflow-launch on PATH, OpenFOAM's environment, the jkrflow Python package, and the variables
# Open MPI needs to run as root.
get_filename_component(_lmp_dir ${LAMMPS_EXECUTABLE} DIRECTORY)
set(_env_foam "")
set(_env_solver "")
if(TARGET lesDemFoam)
  # Sourced in a function: OpenFOAM's bashrc reads the positional arguments as its own settings,
  # and a script that sources this file has arguments of its own. Its noise is hidden.
  set(_env_foam "export OPENFOAM_BASHRC='${OPENFOAM_BASHRC}'
if [ -r \"$OPENFOAM_BASHRC\" ]; then
  _jkrflow_foam() { . \"$OPENFOAM_BASHRC\" >/dev/null 2>&1; }
  _jkrflow_opts=$-; set +eu
  _jkrflow_foam
  case $_jkrflow_opts in *e*) set -e;; esac; case $_jkrflow_opts in *u*) set -u;; esac
  unset -f _jkrflow_foam; unset _jkrflow_opts
else
  echo \"build/env.sh: OpenFOAM's environment '${OPENFOAM_BASHRC}' is missing (run scripts/bootstrap.sh)\" >&2
fi
")
  set(_env_solver "export JKRFLOW_LESDEMFOAM='$<TARGET_FILE:lesDemFoam>'\n")
endif()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/env.sh CONTENT "# Written by CMake (jkrflow's CMakeLists.txt): source it once per shell, '. build/env.sh'.
${_env_foam}export PATH='$<TARGET_FILE_DIR:jkrflow-launch>':'${_lmp_dir}':\"$PATH\"
export LD_LIBRARY_PATH='$<TARGET_FILE_DIR:jkrflow>'\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}   # plugin load jkrflow.so
export PYTHONPATH='${CMAKE_SOURCE_DIR}/python'\${PYTHONPATH:+:\$PYTHONPATH}
export JKRFLOW_LMP='${LAMMPS_EXECUTABLE}' JKRFLOW_PLUGIN='$<TARGET_FILE:jkrflow>'
${_env_solver}if [ \"$(id -u)\" = 0 ]; then   # Open MPI refuses root without these
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
export OMPI_MCA_rmaps_base_oversubscribe=1   # more ranks than cores (the solver's beside LAMMPS's)
# Containers and chroots often forbid the cross-memory attach of Open MPI's shared-memory transport.
export OMPI_MCA_btl_vader_single_copy_mechanism=none
")
