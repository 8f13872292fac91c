# The whole suite runs under CTest: C++ unit tests (GoogleTest), coupler tests under MPI,
# LAMMPS-level tests (lmp + the plugin), OpenFOAM-level tests, and pytest for python/.
find_package(GTest REQUIRED)
find_program(PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)   # Debian's, with numpy/h5py
find_program(MPIEXEC_BIN NAMES mpiexec mpirun REQUIRED)

# Open MPI refuses root without these; on 2 cores the spawn tests need more ranks than cores, and
# waiting ranks should yield the CPU to the working ones.
set(JKRFLOW_MPI_ENV
  OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
  OMPI_MCA_mpi_yield_when_idle=1 OMPI_MCA_btl_vader_single_copy_mechanism=none)
set(JKRFLOW_TEST_ENV ${JKRFLOW_MPI_ENV}
  JKRFLOW_LMP=${LAMMPS_EXECUTABLE} JKRFLOW_PLUGIN=$<TARGET_FILE:jkrflow>
  JKRFLOW_MIXED_FLUID=$<TARGET_FILE:coupler_mixed_fluid_peer>
  PYTHONPATH=${CMAKE_SOURCE_DIR}/python PYTHONDONTWRITEBYTECODE=1)

# --- C++ unit tests of the pure laws
add_executable(test_models unit/test_jkr_contact.cpp unit/test_damping.cpp unit/test_contact.cpp
                           unit/test_fluid_laws.cpp unit/test_agglomerate_stats.cpp
                           unit/test_normal_laws.cpp)
target_link_libraries(test_models PRIVATE jkrflow_models GTest::gtest_main)
gtest_discover_tests(test_models TEST_PREFIX "unit.")

# --- cfd-coupler: spawn + versioned hello, with 1 and 2 parent ranks
# The stand-in CFD solvers' common main (MPI, the parent, the handshake, the end): peer_main.h
add_library(coupler_peer_main STATIC coupler/peer_main.cpp)
target_link_libraries(coupler_peer_main PUBLIC jkrcoupler)
add_executable(coupler_test_peer coupler/test_peer.cpp)
target_link_libraries(coupler_test_peer PRIVATE coupler_peer_main)
add_executable(test_spawn_hello coupler/test_spawn_hello.cpp)
target_link_libraries(test_spawn_hello PRIVATE jkrcoupler GTest::gtest)
target_compile_definitions(test_spawn_hello PRIVATE JKRFLOW_TEST_PEER="$<TARGET_FILE:coupler_test_peer>")
add_dependencies(test_spawn_hello coupler_test_peer)
# One spawn per process (a fresh mpirun per case): a run spawns its solver once, and it keeps
# the upstream intermittent spawn hang of Open MPI 4.1.4 + PMIx 4.2 (openpmix issue 2735) rarer.
set(_spawn_cases OneChild TwoChildrenHaveTheirOwnWorld VersionMismatchIsAClearErrorOnEveryRank
                 MissingSolverIsNamed ZeroRanksRejected)
foreach(case ${_spawn_cases})
  foreach(np 1 2)
    add_test(NAME coupler.${case}.np${np}
             COMMAND ${MPIEXEC_BIN} -np ${np} --oversubscribe $<TARGET_FILE:test_spawn_hello>
                     --gtest_filter=SpawnHello.${case})
    set_tests_properties(coupler.${case}.np${np} PROPERTIES ENVIRONMENT "${JKRFLOW_MPI_ENV}" TIMEOUT 120
                         FAIL_REGULAR_EXPRESSION "0 tests, listed below|Running 0 tests")
  endforeach()
endforeach()
# A solver that never joins MPI: the watchdog turns the would-be hang into a named error.
add_executable(coupler_spawn_not_mpi coupler/spawn_not_mpi.cpp)
target_link_libraries(coupler_spawn_not_mpi PRIVATE jkrcoupler)
add_test(NAME coupler.spawn_of_non_mpi_program_ends_with_error COMMAND $<TARGET_FILE:coupler_spawn_not_mpi>)
set_tests_properties(coupler.spawn_of_non_mpi_program_ends_with_error PROPERTIES ENVIRONMENT "${JKRFLOW_MPI_ENV}"
  TIMEOUT 60 PASS_REGULAR_EXPRESSION "starting the solver '[^']*sleep' \\(MPI_Comm_spawn\\) did not finish within 3 s")
# jkrflow-launch on its own: the report, the status and signal it passes on, the sourced environment.
add_executable(test_launch coupler/test_launch.cpp)
target_link_libraries(test_launch PRIVATE jkrcoupler GTest::gtest_main)
target_compile_definitions(test_launch PRIVATE JKRFLOW_LAUNCHER="$<TARGET_FILE:jkrflow-launch>")
add_dependencies(test_launch jkrflow-launch)
gtest_discover_tests(test_launch TEST_PREFIX "unit.")
# M x N routing: pure unit tests, then the exchange over a real intercommunicator (DEM x CFD ranks).
add_executable(test_routing coupler/test_routing.cpp)
target_link_libraries(test_routing PRIVATE jkrcoupler GTest::gtest_main)
gtest_discover_tests(test_routing TEST_PREFIX "unit.")
add_executable(coupler_exchange_peer coupler/exchange_peer.cpp)
target_link_libraries(coupler_exchange_peer PRIVATE coupler_peer_main)
add_executable(test_exchange coupler/test_exchange.cpp)
target_link_libraries(test_exchange PRIVATE jkrcoupler GTest::gtest)
target_compile_definitions(test_exchange PRIVATE JKRFLOW_EXCHANGE_PEER="$<TARGET_FILE:coupler_exchange_peer>")
add_dependencies(test_exchange coupler_exchange_peer)
foreach(np 1 2)
  foreach(ncfd 1 2)
    add_test(NAME coupler.exchange.${np}x${ncfd}
             COMMAND ${MPIEXEC_BIN} -np ${np} --oversubscribe $<TARGET_FILE:test_exchange>)
    set_tests_properties(coupler.exchange.${np}x${ncfd} PROPERTIES TIMEOUT 120
                         ENVIRONMENT "${JKRFLOW_MPI_ENV};JKRFLOW_TEST_NCFD=${ncfd}")
  endforeach()
endforeach()
# A well-mixed stand-in CFD solver that speaks the whole protocol (LAMMPS-side coupling tests).
add_executable(coupler_mixed_fluid_peer coupler/mixed_fluid_peer.cpp)
target_link_libraries(coupler_mixed_fluid_peer PRIVATE coupler_peer_main)
# Without mpirun: LAMMPS run as a plain program (a singleton) spawns the solver too.
add_test(NAME coupler.OneChild.singleton COMMAND $<TARGET_FILE:test_spawn_hello> --gtest_filter=SpawnHello.OneChild)
set_tests_properties(coupler.OneChild.singleton PROPERTIES ENVIRONMENT "${JKRFLOW_MPI_ENV}" TIMEOUT 120)

# --- LAMMPS-level: the plugin loads into the built lmp, and its physics runs
add_test(NAME lammps.plugin_load
         COMMAND ${LAMMPS_EXECUTABLE} -log none -echo none -var plugin $<TARGET_FILE:jkrflow>
                 -in ${CMAKE_CURRENT_SOURCE_DIR}/lammps/plugin_load.lmp)
set_tests_properties(lammps.plugin_load PROPERTIES ENVIRONMENT "${JKRFLOW_MPI_ENV}" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "pair style plugin jkr/rolling")
add_test(NAME lammps.bad_coefficient_is_named
         COMMAND ${LAMMPS_EXECUTABLE} -log none -echo none -var plugin $<TARGET_FILE:jkrflow>
                 -in ${CMAKE_CURRENT_SOURCE_DIR}/lammps/bad_modulus.lmp)
set_tests_properties(lammps.bad_coefficient_is_named PROPERTIES ENVIRONMENT "${JKRFLOW_MPI_ENV}" TIMEOUT 60
  PASS_REGULAR_EXPRESSION "Young's modulus E = -1 must be > 0")
# One CTest entry per pytest file (LAMMPS start-up dominates: ~0.3 s per run here, ~5 s in a chroot).
foreach(name collision dmt scenes rolling parallel_restart fluid_force agglomerate hdf5 coupling bad_input
             reference_yaml)
  add_test(NAME lammps.${name}
           COMMAND ${PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_${name}.py)
  set_tests_properties(lammps.${name} PROPERTIES ENVIRONMENT "${JKRFLOW_TEST_ENV}" TIMEOUT 900)
endforeach()

# --- Coupled: LAMMPS spawning lesDemFoam, and lesDemFoam on its own. The solver is this tree's, or
# JKRFLOW_LESDEMFOAM: one built in another tree (it does not depend on LAMMPS), so that a tree of a
# second LAMMPS runs the coupled tests without building the solver again.
set(JKRFLOW_LESDEMFOAM "" CACHE FILEPATH "lesDemFoam for the coupled tests when this tree builds none (JKRFLOW_BUILD_OPENFOAM=OFF)")
set(_solver "")
if(TARGET lesDemFoam)
  set(_solver $<TARGET_FILE:lesDemFoam>)
elseif(JKRFLOW_LESDEMFOAM)
  if(NOT EXISTS ${JKRFLOW_LESDEMFOAM})
    message(FATAL_ERROR "jkrflow: JKRFLOW_LESDEMFOAM=${JKRFLOW_LESDEMFOAM} does not exist")
  endif()
  set(_solver ${JKRFLOW_LESDEMFOAM})
  set(OPENFOAM_BASHRC "/usr/share/openfoam/etc/bashrc" CACHE FILEPATH "OpenFOAM environment script")
endif()
if(_solver)
  set(_solver_env "${JKRFLOW_TEST_ENV};JKRFLOW_LESDEMFOAM=${_solver};OPENFOAM_BASHRC=${OPENFOAM_BASHRC}")
  # lesdemfoam_coupling: fix cfd/couple on a periodic box; lesdemfoam_settings: the same at the pipe
  # case's settings (backward, latestTime, PISO, implicit); pipe_environment: lmp -in pipe.in from a
  # shell without OpenFOAM's environment; pipe_demo: the main job shortened; sweep: a two-run micro
  # sweep, killed and resumed; pipe_resume: pipe.in continued from its restart file against the
  # whole run.
  foreach(name lesdemfoam_coupling lesdemfoam_settings pipe_environment pipe_demo sweep pipe_resume)
    add_test(NAME lammps.${name}
             COMMAND ${PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/lammps/test_${name}.py)
    set_tests_properties(lammps.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT "${_solver_env}")
  endforeach()
  # Faults at random points of a coupled run (tests/faults/campaign.py, one trial of each)
  add_test(NAME faults.campaign_short
           COMMAND ${PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/faults/test_faults.py)
  set_tests_properties(faults.campaign_short PROPERTIES TIMEOUT 600 ENVIRONMENT "${_solver_env}")
endif()
# lesDemFoam on a tiny periodic LES channel, against Debian's pimpleFoam
if(TARGET lesDemFoam)
  add_test(NAME openfoam.lesDemFoam_tiny_channel
           COMMAND ${PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/openfoam)
  set_tests_properties(openfoam.lesDemFoam_tiny_channel PROPERTIES TIMEOUT 600 ENVIRONMENT "${_solver_env}")
endif()

# --- Docs as tests: every shell block of README.md and examples/pipe/README.md, in a fresh copy
if(JKRFLOW_BUILD_OPENFOAM)
  add_test(NAME docs.readme_commands
           COMMAND ${PYTHON3} -m pytest -q -s -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_readme_commands.py)
  set_tests_properties(docs.readme_commands PROPERTIES TIMEOUT 3000
    ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;JKRFLOW_BUILD_DIR=${CMAKE_BINARY_DIR};JKRFLOW_LMP=${LAMMPS_EXECUTABLE}")
endif()

# doc/bad_input.md against the tests it names
add_test(NAME docs.bad_input_table
         COMMAND ${PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/docs/test_bad_input_doc.py)

# --- python/
add_test(NAME python.unit COMMAND ${PYTHON3} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
set_tests_properties(python.unit PROPERTIES ENVIRONMENT "${JKRFLOW_TEST_ENV}" TIMEOUT 300)
if(_solver)   # the pipe case's meshing and single-phase run need OpenFOAM and the solver
  set_tests_properties(python.unit PROPERTIES ENVIRONMENT "${_solver_env}")
endif()

# --- The build: a LAMMPS choice CMake cannot honour is named at configure time (before any fetch).
add_test(NAME build.unknown_lammps_is_named
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/configure-1999
                 -D JKRFLOW_LAMMPS=1999 -D JKRFLOW_BUILD_OPENFOAM=OFF -D JKRFLOW_BUILD_TESTS=OFF)
set_tests_properties(build.unknown_lammps_is_named PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "JKRFLOW_LAMMPS=1999 is not a known LAMMPS: 2021")
# A tree whose cache says it fetched LAMMPS 2021 (as a real configure leaves it) refuses 2025.
add_test(NAME build.second_lammps_needs_its_own_tree
         COMMAND ${CMAKE_COMMAND} -S ${CMAKE_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/configure-switch
                 -D JKRFLOW_LAMMPS=2025 -D LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR}
                 -D _JKRFLOW_LAMMPS_FETCHED=2021 -D _JKRFLOW_LAMMPS_FETCHED_DIR=${LAMMPS_SOURCE_DIR}
                 -D JKRFLOW_BUILD_OPENFOAM=OFF -D JKRFLOW_BUILD_TESTS=OFF)
set_tests_properties(build.second_lammps_needs_its_own_tree PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "holds LAMMPS 2021; JKRFLOW_LAMMPS=2025 needs a build tree of its own")
