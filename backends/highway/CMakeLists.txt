# The Highway SIMD backend, an object library whose objects go into the vismo
# library itself, so that consumers of vismo never need Highway's headers.
add_library(vismo_backend_highway OBJECT backend_highway.cc)
target_include_directories(vismo_backend_highway PRIVATE
  ${PROJECT_SOURCE_DIR}            # "backends/highway/..." (HWY_TARGET_INCLUDE)
  ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_BINARY_DIR}/include
  ${PROJECT_SOURCE_DIR}/src)       # backends.hpp
target_link_libraries(vismo_backend_highway PRIVATE hwy::hwy)
target_compile_features(vismo_backend_highway PRIVATE cxx_std_17)
vismo_set_warnings(vismo_backend_highway)
target_compile_definitions(vismo_backend_highway PRIVATE VISMO_HAVE_HIGHWAY)
