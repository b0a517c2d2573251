# The Highway SIMD backend, an object library whose objects go into the vismo
# library itself, so that consumers of vismo never need Highway's headers.
add_library(vismo_backend_highway OBJECT backend_highway.cc scene_marcher_highway.cc ray_setup.cc survey_row.cc
  active_runs.cc visible_gradient_row.cc visible_normal_turn_row.cc)
target_include_directories(vismo_backend_highway PRIVATE
  ${PROJECT_SOURCE_DIR}            # "backends/highway/..." (HWY_TARGET_INCLUDE)
  ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_BINARY_DIR}/include
  ${PROJECT_SOURCE_DIR}/src/include   # vismo/detail/...
  ${PROJECT_SOURCE_DIR}/src)       # backends.hpp
target_link_libraries(vismo_backend_highway PRIVATE hwy::hwy)
target_compile_features(vismo_backend_highway PRIVATE cxx_std_17)
# Its objects go into libvismo, shared or static (and then perhaps into a parent's shared library).
set_target_properties(vismo_backend_highway PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Kernel units: the sanitizer build leaves out use-after-scope here (top-level CMakeLists.txt).
target_compile_options(vismo_backend_highway PRIVATE ${VISMO_KERNEL_SANITIZE_OPTIONS})
vismo_set_warnings(vismo_backend_highway)
# The ray set-up, the macro-cell traversal, the gradient's squares and the
# normals' cosines must round exactly as their scalar references do: no
# multiply-add contraction on the targets that have FMA.
set_source_files_properties(ray_setup.cc active_runs.cc visible_gradient_row.cc visible_normal_turn_row.cc
                            PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
