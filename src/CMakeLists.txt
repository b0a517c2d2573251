# vismo's internal headers (src/include/vismo/detail: kernels, block tables,
# ray queues, lane ops, compositing internals), in namespace vismo::detail.
# For the library, its backends, and the tests, benchmarks and app that
# exercise internals; never installed, never part of vismo's interface.
add_library(vismo_internal_headers INTERFACE)
target_include_directories(vismo_internal_headers INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)

# The vismo library: header-mostly kernels plus the compiled pipeline,
# backends and image output.
add_library(vismo ${VISMO_LIBRARY_TYPE}
  backends.cpp
  backend_scalar.cpp
  colormap.cpp
  common_grid.cpp
  frame/agree.cpp
  frame/band.cpp
  frame/band_pipeline.cpp
  frame/composite.cpp
  frame/fingerprint.cpp
  frame/ghost_copy.cpp
  frame/ghost_exchange.cpp
  frame/ghost_layers.cpp
  frame/layer.cpp
  frame/mark_traversal.cpp
  frame/march.cpp
  frame/merge.cpp
  frame/output.cpp
  frame/placed_second.cpp
  frame/plan.cpp
  frame/volume_step.cpp
  frame/normal_turn.cpp
  frame/queue.cpp
  frame/survey.cpp
  frame/survey_cache.cpp
  frame/validation.cpp
  hit_polish.cpp
  image.cpp
  image_bytes.cpp
  image_io_loader.cpp
  mixed_scene.cpp
  render.cpp
  slice_pass.cpp
  thread_count.cpp
  transfer_function.cpp
  volume_cells.cpp)
add_library(vismo::vismo ALIAS vismo)
# The scalar backend's kernels: the sanitizer build leaves out use-after-scope here
# (top-level CMakeLists.txt).
if(VISMO_KERNEL_SANITIZE_OPTIONS)
  set_source_files_properties(backend_scalar.cpp PROPERTIES COMPILE_OPTIONS "${VISMO_KERNEL_SANITIZE_OPTIONS}")
endif()
# Position-independent so that a parent's shared library can take in a static vismo.
set_target_properties(vismo PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_features(vismo PUBLIC cxx_std_17)
target_include_directories(vismo
  PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
         $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vismo PRIVATE Threads::Threads)
# Image output: a module loaded on the first write when libvismo is shared
# (so processes that never write images never load OpenImageIO), compiled in
# when it is static.
get_target_property(vismo_library_type vismo TYPE)
if(vismo_library_type STREQUAL "STATIC_LIBRARY")
  target_sources(vismo PRIVATE image_io.cpp atomic_file.cpp)
  target_link_libraries(vismo PRIVATE PkgConfig::OIIO)
  target_compile_definitions(vismo PRIVATE VISMO_IMAGE_IO_BUILTIN)
else()
  add_library(vismo_image_io MODULE image_io.cpp atomic_file.cpp)
  # vismo's headers only: the module is loaded into processes that already
  # hold libvismo, and must not depend on it at build time (vismo depends on it).
  target_include_directories(vismo_image_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/include
                                                    ${PROJECT_SOURCE_DIR}/include
                                                    ${PROJECT_BINARY_DIR}/include)
  target_compile_features(vismo_image_io PRIVATE cxx_std_17)
  target_link_libraries(vismo_image_io PRIVATE PkgConfig::OIIO)
  vismo_set_warnings(vismo_image_io)
  target_link_libraries(vismo PRIVATE ${CMAKE_DL_LIBS})
  # Whatever links vismo can write images: build the module with it.
  add_dependencies(vismo vismo_image_io)
endif()
target_compile_definitions(vismo PRIVATE VISMO_DEFAULT_BACKEND=${VISMO_BACKEND})
set_target_properties(vismo PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
vismo_set_warnings(vismo)

# Backends beyond scalar: object libraries whose code goes into libvismo, so
# the installed target needs none of their dependencies (Highway) in consumers.
# Each adds its table to the registry below: a generated translation unit of
# libvismo itself, so a static libvismo keeps every backend it lists.
set(vismo_backend_includes "")
set(vismo_backend_entries "")
if(VISMO_WITH_HIGHWAY)
  add_subdirectory(${PROJECT_SOURCE_DIR}/backends/highway ${PROJECT_BINARY_DIR}/backends/highway)
  target_sources(vismo PRIVATE $<TARGET_OBJECTS:vismo_backend_highway>)
  target_link_libraries(vismo PRIVATE hwy::hwy)
  string(APPEND vismo_backend_includes "#include \"backends/highway/backend_highway.hpp\"\n")
  string(APPEND vismo_backend_entries ", &highway_backend_ops()")
endif()
if(VISMO_WITH_VE)
  add_subdirectory(${PROJECT_SOURCE_DIR}/backends/ve ${PROJECT_BINARY_DIR}/backends/ve)
  target_sources(vismo PRIVATE $<TARGET_OBJECTS:vismo_backend_ve>)
  string(APPEND vismo_backend_includes "#include \"backends/ve/backend_ve.hpp\"\n")
  string(APPEND vismo_backend_entries ", &ve_backend_ops()")
endif()
set(VISMO_BACKEND_INCLUDES "${vismo_backend_includes}")
set(VISMO_BACKEND_ENTRIES "${vismo_backend_entries}")
configure_file(backend_registry.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/backend_registry.cpp @ONLY)
target_sources(vismo PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/backend_registry.cpp)
target_include_directories(vismo PRIVATE ${PROJECT_SOURCE_DIR})

# Level statistics and distributed rendering (MPI-free: any vismo::Communicator),
# and the MPI transport as its own target vismo::mpi.
target_sources(vismo PRIVATE statistics.cpp)
add_subdirectory(composite)
if(VISMO_WITH_MPI)
  add_subdirectory(mpi)
endif()

# The in-situ Renderer and its YAML configuration: target vismo::insitu.
if(VISMO_WITH_INSITU)
  add_subdirectory(insitu)
endif()
