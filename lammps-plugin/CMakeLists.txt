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
  fix_cfd_couple.cpp
  material_input.cpp)
target_link_libraries(jkrflow PRIVATE lammps_headers jkrflow_models jkrcoupler)

# Run output (fix jkrflow/hdf5) needs parallel HDF5 (Debian: libhdf5-openmpi-dev); without it the
# plugin builds and runs, and that one style is left out.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HDF5_MPI IMPORTED_TARGET hdf5-openmpi)
endif()
if(HDF5_MPI_FOUND)
  target_sources(jkrflow PRIVATE h5_file.cpp fix_jkrflow_hdf5.cpp)
  target_link_libraries(jkrflow PRIVATE PkgConfig::HDF5_MPI)
  target_compile_definitions(jkrflow PRIVATE JKRFLOW_HAVE_HDF5=1)
  # HDF5 registers an atexit handler when first used; LAMMPS dlclose()s plugins before exit, which
  # would unmap it (segfault at exit). Keep the plugin, and with it libhdf5, loaded.
  target_link_options(jkrflow PRIVATE "LINKER:-z,nodelete")
else()
  message(WARNING "jkrflow: parallel HDF5 (pkg-config hdf5-openmpi) not found: fix jkrflow/hdf5 is left out")
endif()
target_compile_definitions(jkrflow PRIVATE JKRFLOW_VERSION="${PROJECT_VERSION}")
# -fno-math-errno: sqrt becomes one instruction (no errno branch); nothing here reads errno.
target_compile_options(jkrflow PRIVATE -Wall -Wextra -Wno-unused-parameter -fno-math-errno)
set_target_properties(jkrflow PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
if(JKRFLOW_LAMMPS_TARGET)
  add_dependencies(jkrflow ${JKRFLOW_LAMMPS_TARGET})
endif()
install(TARGETS jkrflow LIBRARY DESTINATION lib/jkrflow)
