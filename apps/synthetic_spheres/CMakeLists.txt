# The synthetic-spheres dataset (a library shared with tests and benchmarks)
# and the app that renders the paper's sphere scenes.
add_library(vismo_spheres STATIC spheres.cpp)
target_include_directories(vismo_spheres PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Tests, benchmarks and the app link it, and with it vismo's internal headers.
target_link_libraries(vismo_spheres PUBLIC vismo::vismo vismo_internal_headers PRIVATE Threads::Threads)
target_compile_features(vismo_spheres PUBLIC cxx_std_17)
vismo_set_warnings(vismo_spheres)

if(VISMO_BUILD_APPS)
  add_executable(synthetic_spheres main.cpp slice_flags.cpp sweep.cpp volume_sweep.cpp)
  target_link_libraries(synthetic_spheres PRIVATE vismo_spheres)
  target_compile_features(synthetic_spheres PRIVATE cxx_std_20)
  vismo_set_warnings(synthetic_spheres)
  # Distributed rendering (mpirun -np P) when vismo::mpi is built; one process otherwise.
  target_sources(synthetic_spheres PRIVATE distributed.cpp table1.cpp)
  if(TARGET vismo::mpi)
    target_link_libraries(synthetic_spheres PRIVATE vismo::mpi)
    target_compile_definitions(synthetic_spheres PRIVATE VISMO_SPHERES_WITH_MPI)
  endif()
  # --config FILE renders through the in-situ Renderer when it is built.
  if(TARGET vismo::insitu)
    target_sources(synthetic_spheres PRIVATE config_run.cpp)
    target_link_libraries(synthetic_spheres PRIVATE vismo::insitu)
    target_compile_definitions(synthetic_spheres PRIVATE VISMO_SPHERES_WITH_INSITU)
  endif()
endif()
