# lesDemFoam: the LES side of jkrflow (OpenFOAM v1912 application).
jkrflow_add_openfoam_executable(lesDemFoam lesDemFoam/lesDemFoam.C)
target_include_directories(lesDemFoam PRIVATE lesDemFoam)
install(TARGETS lesDemFoam RUNTIME DESTINATION bin)
