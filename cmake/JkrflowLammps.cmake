# Where the LAMMPS that loads the plugin comes from.
#
# Default: a Debian LAMMPS source package, chosen by JKRFLOW_LAMMPS, built once with PLUGIN and
# GRANULAR into ${CMAKE_BINARY_DIR}/deps/lammps-build and reused by every later build of that tree:
#   2021  LAMMPS 29 Sep 2021, Debian 12's package (scripts/fetch-sources.sh)
#   2025  LAMMPS 4 Feb 2025, Debian 13's package (scripts/fetch-lammps-trixie.sh)
# One build tree holds one LAMMPS: build the other in a second tree (scripts/test.sh does).
# Own LAMMPS: -D LAMMPS_SOURCE_DIR=<lammps>/src -D LAMMPS_EXECUTABLE=<its lmp> (a shared-library,
# PLUGIN-enabled build of that same tree: a plugin is specific to the LAMMPS it was compiled against).
set(JKRFLOW_LAMMPS 2021 CACHE STRING "Debian LAMMPS to fetch and build when LAMMPS_SOURCE_DIR is empty: 2021 or 2025")
set_property(CACHE JKRFLOW_LAMMPS PROPERTY STRINGS 2021 2025)
set(LAMMPS_SOURCE_DIR "" CACHE PATH "LAMMPS src/ folder to compile the plugin against (empty: fetch the one JKRFLOW_LAMMPS names)")
set(LAMMPS_EXECUTABLE "" CACHE FILEPATH "lmp that loads the plugin (empty: build it from LAMMPS_SOURCE_DIR)")
option(LAMMPS_EXCEPTIONS "The host LAMMPS was built with -DLAMMPS_EXCEPTIONS=on (changes class Error)" ON)
set(JKRFLOW_DEPS_DIR ${CMAKE_BINARY_DIR}/deps)

if(NOT JKRFLOW_LAMMPS MATCHES "^(2021|2025)$")
  message(FATAL_ERROR "jkrflow: JKRFLOW_LAMMPS=${JKRFLOW_LAMMPS} is not a known LAMMPS: 2021 (Debian 12's, "
                      "29 Sep 2021) or 2025 (Debian 13's, 4 Feb 2025); for another LAMMPS set LAMMPS_SOURCE_DIR "
                      "and LAMMPS_EXECUTABLE")
endif()
# A tree whose LAMMPS was fetched for one JKRFLOW_LAMMPS keeps it: its lmp build and plugin match it.
if(_JKRFLOW_LAMMPS_FETCHED AND LAMMPS_SOURCE_DIR STREQUAL _JKRFLOW_LAMMPS_FETCHED_DIR
   AND NOT JKRFLOW_LAMMPS STREQUAL _JKRFLOW_LAMMPS_FETCHED)
  message(FATAL_ERROR "jkrflow: this build tree (${CMAKE_BINARY_DIR}) holds LAMMPS ${_JKRFLOW_LAMMPS_FETCHED}; "
                      "JKRFLOW_LAMMPS=${JKRFLOW_LAMMPS} needs a build tree of its own (cmake -S . -B <new folder> "
                      "-D JKRFLOW_LAMMPS=${JKRFLOW_LAMMPS})")
endif()
if(NOT LAMMPS_SOURCE_DIR)
  if(JKRFLOW_LAMMPS STREQUAL "2021")
    include(JkrflowDebianSources)
    jkrflow_fetch_debian_source(lammps _lammps_root)
  elseif(JKRFLOW_LAMMPS STREQUAL "2025")
    execute_process(
      COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fetch-lammps-trixie.sh ${JKRFLOW_DEPS_DIR}/src
      OUTPUT_VARIABLE _out RESULT_VARIABLE _rc)
    if(NOT _rc EQUAL 0)
      message(FATAL_ERROR "jkrflow: fetching Debian 13's LAMMPS source failed (scripts/fetch-lammps-trixie.sh, message above)")
    endif()
    string(REGEX MATCH "LAMMPS_SOURCE_DIR=([^\n]*)/src" _m "${_out}")
    set(_lammps_root ${CMAKE_MATCH_1})
  endif()
  set(LAMMPS_SOURCE_DIR ${_lammps_root}/src CACHE PATH "" FORCE)
  set(_JKRFLOW_LAMMPS_FETCHED ${JKRFLOW_LAMMPS} CACHE INTERNAL "JKRFLOW_LAMMPS whose source this tree fetched")
  set(_JKRFLOW_LAMMPS_FETCHED_DIR ${LAMMPS_SOURCE_DIR} CACHE INTERNAL "")
endif()
if(NOT EXISTS ${LAMMPS_SOURCE_DIR}/lammps.h)
  message(FATAL_ERROR "jkrflow: LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS src/ folder (no lammps.h)")
endif()

# Numeric LAMMPS version (e.g. 20210929) from version.h, for the API guards in the plugin.
file(STRINGS ${LAMMPS_SOURCE_DIR}/version.h _v REGEX "LAMMPS_VERSION ")
string(REGEX MATCH "\"([0-9]+) ([A-Za-z]+) ([0-9]+)\"" _m "${_v}")
set(_months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
list(FIND _months ${CMAKE_MATCH_2} _mi)
math(EXPR _mi "${_mi} + 1")
set(_day ${CMAKE_MATCH_1})
if(_mi LESS 10)
  set(_mi "0${_mi}")
endif()
if(_day LESS 10)
  set(_day "0${_day}")
endif()
set(JKRFLOW_LAMMPS_VERSION "${CMAKE_MATCH_3}${_mi}${_day}")
message(STATUS "jkrflow: LAMMPS ${JKRFLOW_LAMMPS_VERSION} headers from ${LAMMPS_SOURCE_DIR}")

# Header-only interface of the host LAMMPS, with the defines that fix its class layouts.
add_library(lammps_headers INTERFACE)
target_include_directories(lammps_headers INTERFACE ${LAMMPS_SOURCE_DIR})
target_compile_definitions(lammps_headers INTERFACE LAMMPS_SMALLBIG JKRFLOW_LAMMPS_VERSION=${JKRFLOW_LAMMPS_VERSION})
if(LAMMPS_EXCEPTIONS)
  target_compile_definitions(lammps_headers INTERFACE LAMMPS_EXCEPTIONS)
endif()
target_link_libraries(lammps_headers INTERFACE MPI::MPI_CXX)

if(NOT LAMMPS_EXECUTABLE)
  include(ExternalProject)
  get_filename_component(_lammps_cmake ${LAMMPS_SOURCE_DIR}/../cmake ABSOLUTE)
  set(_lmp_build ${JKRFLOW_DEPS_DIR}/lammps-build)
  ExternalProject_Add(lammps_host
    SOURCE_DIR ${_lammps_cmake}
    BINARY_DIR ${_lmp_build}
    PREFIX ${JKRFLOW_DEPS_DIR}/lammps-ep
    CMAKE_ARGS
      -DCMAKE_BUILD_TYPE=Release
      -DBUILD_MPI=on -DBUILD_OMP=off -DBUILD_SHARED_LIBS=on -DLAMMPS_EXCEPTIONS=on
      -DPKG_GRANULAR=on -DPKG_PLUGIN=on
      -DWITH_JPEG=off -DWITH_PNG=off -DWITH_FFMPEG=off -DWITH_GZIP=on
      -DBUILD_DOC=off -DBUILD_TOOLS=off -DENABLE_TESTING=off
    INSTALL_COMMAND ""
    BUILD_BYPRODUCTS ${_lmp_build}/lmp
    LOG_CONFIGURE ON LOG_BUILD ON LOG_OUTPUT_ON_FAILURE ON)
  set(LAMMPS_EXECUTABLE ${_lmp_build}/lmp)
  set(JKRFLOW_LAMMPS_TARGET lammps_host)
endif()
message(STATUS "jkrflow: lmp = ${LAMMPS_EXECUTABLE}")
