# lesDemFoam: the LES side of jkrflow (OpenFOAM v1912 application), with its coupling to LAMMPS.
jkrflow_add_openfoam_executable(lesDemFoam lesDemFoam/lesDemFoam.C lesDemFoam/demCoupling.C lesDemFoam/cellFacePlanes.C
  lesDemFoam/particleSmoothing.C)
target_include_directories(lesDemFoam PRIVATE lesDemFoam)
target_link_libraries(lesDemFoam PRIVATE jkrcoupler)
install(TARGETS lesDemFoam RUNTIME DESTINATION bin)
