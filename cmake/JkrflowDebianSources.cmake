# jkrflow_fetch_debian_source(PACKAGE ROOT_VAR): one of Debian 12's source packages (lammps or
# openfoam), unpacked into ${CMAKE_BINARY_DIR}/deps/src by scripts/fetch-sources.sh (which also
# makes OpenFOAM's lnInclude/ folders; a second call costs nothing). Sets ROOT_VAR to its tree.
function(jkrflow_fetch_debian_source package root_var)
  execute_process(
    COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/fetch-sources.sh ${CMAKE_BINARY_DIR}/deps/src ${package}
    OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "jkrflow: fetching Debian's ${package} source failed (run scripts/install-deps.sh first)")
  endif()
  string(TOUPPER ${package} _up)
  string(REGEX MATCH "${_up}_SOURCE_DIR=([^\n]*)" _m "${out}")
  set(${root_var} ${CMAKE_MATCH_1} PARENT_SCOPE)
endfunction()
