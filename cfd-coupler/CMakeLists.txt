# cfd-coupler: the DEM <-> CFD exchange library (MPI only in its interface).
find_package(Threads REQUIRED)
add_library(jkrcoupler SHARED src/intercomm.cpp src/watchdog.cpp src/routing.cpp src/exchange.cpp src/session.cpp)
target_include_directories(jkrcoupler PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(jkrcoupler PUBLIC MPI::MPI_CXX PRIVATE Threads::Threads)
target_compile_options(jkrcoupler PRIVATE -Wall -Wextra)
set_target_properties(jkrcoupler PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS jkrcoupler LIBRARY DESTINATION lib)

if(JKRFLOW_BUILD_OPENFOAM)
  add_subdirectory(openfoam)
endif()
