# Differential tests of the lane-ops backends against the scalar reference,
# and the Highway backend once per SIMD target this machine can run.
vismo_add_gtest(test_backend_differential SOURCES test_backend_differential.cpp)
target_include_directories(test_backend_differential PRIVATE ${PROJECT_SOURCE_DIR}/src)
vismo_add_gtest(test_backend_end_to_end SOURCES test_backend_end_to_end.cpp)

# HWY_IS_TEST compiles every attainable target (AVX3, AVX2, SSE4, SSSE3,
# SCALAR on x86) and the suite runs each this CPU supports as its own case.
if(VISMO_WITH_HIGHWAY)
  vismo_add_gtest(test_highway_targets SOURCES test_highway_targets.cc LIBS hwy::hwy)
  target_include_directories(test_highway_targets PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_highway_targets PRIVATE HWY_IS_TEST=1)
endif()
