# Compiling applications against Debian's OpenFOAM v1912 (binaries in /usr/lib, no headers):
# headers come from Debian's source package with lnInclude/ folders (scripts/fetch-sources.sh),
# compiled with OpenFOAM's own flags (C++11, WM_DP, 32-bit labels): it was verified that this
# gives results bit-identical to Debian's own solvers.
# Own OpenFOAM v1912: -D OPENFOAM_SOURCE_DIR=<OpenFOAM> (with lnInclude/ made) -D OPENFOAM_LIB_DIR=...
set(OPENFOAM_SOURCE_DIR "" CACHE PATH "OpenFOAM v1912 source tree (headers)")
set(OPENFOAM_LIB_DIR "/usr/lib" CACHE PATH "Folder holding libOpenFOAM.so and the other OpenFOAM libraries")
set(OPENFOAM_BASHRC "/usr/share/openfoam/etc/bashrc" CACHE FILEPATH "OpenFOAM environment script")

if(NOT OPENFOAM_SOURCE_DIR)
  include(JkrflowDebianSources)
  jkrflow_fetch_debian_source(openfoam _openfoam_root)
  set(OPENFOAM_SOURCE_DIR ${_openfoam_root} CACHE PATH "" FORCE)
endif()
if(NOT EXISTS ${OPENFOAM_SOURCE_DIR}/src/finiteVolume/lnInclude/fvCFD.H)
  message(FATAL_ERROR "jkrflow: OPENFOAM_SOURCE_DIR=${OPENFOAM_SOURCE_DIR} has no src/finiteVolume/lnInclude/fvCFD.H "
                      "(make the lnInclude folders: scripts/fetch-sources.sh does)")
endif()
find_library(OPENFOAM_LIB OpenFOAM PATHS ${OPENFOAM_LIB_DIR} NO_DEFAULT_PATH)
if(NOT OPENFOAM_LIB)
  message(FATAL_ERROR "jkrflow: no libOpenFOAM.so in OPENFOAM_LIB_DIR=${OPENFOAM_LIB_DIR} (apt-get install openfoam)")
endif()
message(STATUS "jkrflow: OpenFOAM headers from ${OPENFOAM_SOURCE_DIR}, libraries from ${OPENFOAM_LIB_DIR}")

set(_foam_src ${OPENFOAM_SOURCE_DIR}/src)
add_library(openfoam_v1912 INTERFACE)
target_include_directories(openfoam_v1912 SYSTEM INTERFACE
  ${_foam_src}/finiteVolume/lnInclude
  ${_foam_src}/meshTools/lnInclude
  ${_foam_src}/sampling/lnInclude
  ${_foam_src}/fvOptions/lnInclude
  ${_foam_src}/TurbulenceModels/turbulenceModels/lnInclude
  ${_foam_src}/TurbulenceModels/incompressible/lnInclude
  ${_foam_src}/transportModels
  ${_foam_src}/transportModels/incompressible/lnInclude
  ${_foam_src}/transportModels/incompressible/singlePhaseTransportModel
  ${_foam_src}/OpenFOAM/lnInclude
  ${_foam_src}/OSspecific/POSIX/lnInclude)
target_compile_definitions(openfoam_v1912 INTERFACE OPENFOAM=1912 WM_DP WM_LABEL_SIZE=32 NoRepository)
target_compile_options(openfoam_v1912 INTERFACE -m64 -pthread -ftemplate-depth-100 -fPIC -O3
  -Wno-old-style-cast -Wno-deprecated-declarations)
# --no-as-needed: the libraries register their run-time selectable models when loaded, even when
# the solver references none of their symbols directly.
target_link_options(openfoam_v1912 INTERFACE "LINKER:--add-needed" "LINKER:--no-as-needed")
target_link_directories(openfoam_v1912 INTERFACE ${OPENFOAM_LIB_DIR})
target_link_libraries(openfoam_v1912 INTERFACE
  finiteVolume fvOptions meshTools sampling turbulenceModels incompressibleTurbulenceModels
  incompressibleTransportModels OpenFOAM dl m)

# jkrflow_add_openfoam_library(NAME SOURCES...): a shared library of OpenFOAM classes, lib/libNAME.so,
# compiled as OpenFOAM v1912 compiles its own (its flags, C++11); what links it gets those flags too.
function(jkrflow_add_openfoam_library name)
  add_library(${name} SHARED ${ARGN})
  target_link_libraries(${name} PUBLIC openfoam_v1912)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
endfunction()

# jkrflow_add_openfoam_executable(NAME SOURCES...): an OpenFOAM application; C++11 as OpenFOAM v1912.
function(jkrflow_add_openfoam_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE openfoam_v1912)
  set_target_properties(${name} PROPERTIES CXX_STANDARD 11 CXX_EXTENSIONS OFF
                        RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endfunction()
