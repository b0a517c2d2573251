# The synthetic-spheres dataset (a library shared with tests and benchmarks)
# and the app that renders the paper's sphere scenes.
add_library(vismo_spheres STATIC spheres.cpp)
target_include_directories(vismo_spheres PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vismo_spheres PUBLIC vismo::vismo PRIVATE Threads::Threads)
target_compile_features(vismo_spheres PUBLIC cxx_std_17)
vismo_set_warnings(vismo_spheres)

if(VISMO_BUILD_APPS)
  add_executable(synthetic_spheres main.cpp sweep.cpp)
  target_link_libraries(synthetic_spheres PRIVATE vismo_spheres)
  target_compile_features(synthetic_spheres PRIVATE cxx_std_20)
  vismo_set_warnings(synthetic_spheres)
endif()
