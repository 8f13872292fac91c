# jkrflow.so: the LAMMPS plugin. Compiled against the same LAMMPS source tree as the lmp that
# loads it (class layouts differ between versions); no link to liblammps: lmp exports the symbols.
add_library(jkrflow_models INTERFACE)
target_include_directories(jkrflow_models INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})

add_library(jkrflow MODULE
  jkrflow_plugin.cpp
  pair_jkr_rolling.cpp
  fix_wall_jkr.cpp
  fix_fluid_force.cpp
  compute_agglomerate.cpp
  material_input.cpp)
target_link_libraries(jkrflow PRIVATE lammps_headers jkrflow_models)
target_compile_definitions(jkrflow PRIVATE JKRFLOW_VERSION="${PROJECT_VERSION}")
target_compile_options(jkrflow PRIVATE -Wall -Wextra -Wno-unused-parameter)
set_target_properties(jkrflow PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(JKRFLOW_LAMMPS_TARGET)
  add_dependencies(jkrflow ${JKRFLOW_LAMMPS_TARGET})
endif()
install(TARGETS jkrflow LIBRARY DESTINATION lib/jkrflow)
