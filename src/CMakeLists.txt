# The vismo library: header-mostly kernels plus the compiled pipeline,
# backends and image output.
add_library(vismo
  backends.cpp
  backend_scalar.cpp
  colormap.cpp
  image_io.cpp
  mixed_scene.cpp
  render.cpp
  thread_count.cpp
  transfer_function.cpp)
add_library(vismo::vismo ALIAS vismo)
target_compile_features(vismo PUBLIC cxx_std_17)
target_include_directories(vismo
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vismo PRIVATE PkgConfig::OIIO Threads::Threads)
target_compile_definitions(vismo PRIVATE VISMO_DEFAULT_BACKEND=${VISMO_BACKEND})
set_target_properties(vismo PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
vismo_set_warnings(vismo)

# Backends beyond scalar: object libraries whose code goes into libvismo, so
# the installed target needs none of their dependencies (Highway) in consumers.
if(VISMO_WITH_HIGHWAY)
  add_subdirectory(${PROJECT_SOURCE_DIR}/backends/highway ${PROJECT_BINARY_DIR}/backends/highway)
  target_sources(vismo PRIVATE $<TARGET_OBJECTS:vismo_backend_highway>)
  target_link_libraries(vismo PRIVATE hwy::hwy)
  target_compile_definitions(vismo PRIVATE VISMO_HAVE_HIGHWAY)
endif()
if(VISMO_WITH_VE)
  add_subdirectory(${PROJECT_SOURCE_DIR}/backends/ve ${PROJECT_BINARY_DIR}/backends/ve)
  target_sources(vismo PRIVATE $<TARGET_OBJECTS:vismo_backend_ve>)
  target_compile_definitions(vismo PRIVATE VISMO_HAVE_VE)
endif()

# Level statistics and distributed rendering (MPI-free: any vismo::Communicator),
# and the MPI transport as its own target vismo::mpi.
target_sources(vismo PRIVATE statistics.cpp)
add_subdirectory(composite)
if(VISMO_WITH_MPI)
  add_subdirectory(mpi)
endif()
