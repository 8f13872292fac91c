# The LES side of jkrflow (OpenFOAM v1912), laid out as OpenFOAM's own sources: the coupling as a
# library of run-time selectable classes (src/demCoupling: libjkrflowDemCoupling.so), and the
# solver lesDemFoam that uses it (applications/solvers/lesDemFoam).
set(_src ${CMAKE_CURRENT_SOURCE_DIR}/src/demCoupling)
jkrflow_add_openfoam_library(jkrflowDemCoupling
  ${_src}/demCouplingTools/demCouplingTools.C
  ${_src}/demCouplingConnection/demCouplingConnection.C
  ${_src}/demParticles/demParticles.C
  ${_src}/cellFacePlanes/cellFacePlanes.C
  ${_src}/particleLocator/particleLocator/particleLocator.C
  ${_src}/particleLocator/particleLocator/particleLocatorNew.C
  ${_src}/particleLocator/faceWalk/faceWalkLocator.C
  ${_src}/voidFraction/particleSmoothing/particleSmoothing.C
  ${_src}/voidFraction/voidFraction/voidFraction.C
  ${_src}/voidFraction/voidFraction/voidFractionNew.C
  ${_src}/voidFraction/divided/dividedVoidFraction.C
  ${_src}/voidFraction/centred/centredVoidFraction.C
  ${_src}/momentumCoupling/momentumCoupling/momentumCoupling.C
  ${_src}/momentumCoupling/momentumCoupling/momentumCouplingNew.C
  ${_src}/momentumCoupling/implicit/implicitMomentumCoupling.C
  ${_src}/momentumCoupling/explicit/explicitMomentumCoupling.C
  ${_src}/fluidSampler/fluidSampler/fluidSampler.C
  ${_src}/fluidSampler/fluidSampler/fluidSamplerNew.C
  ${_src}/fluidSampler/cellPoint/cellPointSampler.C
  ${_src}/functionObjects/demCouplingLog/demCouplingLog.C
  ${_src}/demCoupling/demCoupling.C)
# Every folder with headers, as OpenFOAM's lnInclude/ would gather them.
file(GLOB_RECURSE _headers CONFIGURE_DEPENDS ${_src}/*.H)
set(_include_dirs "")
foreach(h ${_headers})
  get_filename_component(d ${h} DIRECTORY)
  list(APPEND _include_dirs ${d})
endforeach()
list(REMOVE_DUPLICATES _include_dirs)
target_include_directories(jkrflowDemCoupling PUBLIC ${_include_dirs})
target_link_libraries(jkrflowDemCoupling PUBLIC jkrcoupler)
install(TARGETS jkrflowDemCoupling LIBRARY DESTINATION lib)

jkrflow_add_openfoam_executable(lesDemFoam applications/solvers/lesDemFoam/lesDemFoam.C)
target_include_directories(lesDemFoam PRIVATE applications/solvers/lesDemFoam)
target_link_libraries(lesDemFoam PRIVATE jkrflowDemCoupling)
install(TARGETS lesDemFoam RUNTIME DESTINATION bin)
