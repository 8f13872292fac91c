# jkrflow_fetch_debian_sources(LAMMPS_ROOT_VAR OPENFOAM_ROOT_VAR): Debian's LAMMPS and OpenFOAM
# source packages, unpacked into ${CMAKE_BINARY_DIR}/deps/src by scripts/fetch-sources.sh (which
# also makes OpenFOAM's lnInclude/ folders; a second call costs nothing). Sets both variables.
function(jkrflow_fetch_debian_sources lammps_var openfoam_var)
  execute_process(
    COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fetch-sources.sh ${CMAKE_BINARY_DIR}/deps/src
    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "jkrflow: fetching Debian's LAMMPS/OpenFOAM sources failed (run scripts/install-deps.sh first)")
  endif()
  string(REGEX MATCH "LAMMPS_SOURCE_DIR=([^\n]*)" _m "${out}")
  set(${lammps_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
  string(REGEX MATCH "OPENFOAM_SOURCE_DIR=([^\n]*)" _m "${out}")
  set(${openfoam_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
