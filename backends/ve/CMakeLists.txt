# The VE backend, an object library linked into the vismo library. Exactly
# C++17: NEC's compiler is the limit for everything this build includes.
add_library(vismo_backend_ve OBJECT backend_ve.cpp)
set_target_properties(vismo_backend_ve PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_include_directories(vismo_backend_ve PRIVATE
  ${PROJECT_SOURCE_DIR}
  ${PROJECT_SOURCE_DIR}/include
  ${PROJECT_BINARY_DIR}/include
  ${PROJECT_SOURCE_DIR}/src/include   # vismo/detail/...
  ${PROJECT_SOURCE_DIR}/src)
# Its objects go into libvismo, shared or static (and then perhaps into a parent's shared library).
set_target_properties(vismo_backend_ve PROPERTIES POSITION_INDEPENDENT_CODE ON)
# A kernel unit: the sanitizer build leaves out use-after-scope here (top-level CMakeLists.txt).
target_compile_options(vismo_backend_ve PRIVATE ${VISMO_KERNEL_SANITIZE_OPTIONS})
vismo_set_warnings(vismo_backend_ve)
