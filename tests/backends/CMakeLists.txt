# Differential tests of the lane-ops backends against the scalar reference,
# and the Highway backend once per SIMD target this machine can run.
vismo_add_gtest(test_backend_differential SOURCES test_backend_differential.cpp)
target_include_directories(test_backend_differential PRIVATE ${PROJECT_SOURCE_DIR}/src)
vismo_add_gtest(test_backend_end_to_end SOURCES test_backend_end_to_end.cpp TRAP_FP)

if(VISMO_WITH_HIGHWAY)
  # options.backend scalar runs no Highway code (Highway's dispatch hook).
  vismo_add_gtest(test_backend_isolation SOURCES test_backend_isolation.cc LIBS hwy::hwy)

  # HWY_IS_TEST compiles every attainable target (AVX3, AVX2, SSE4, SSSE3,
  # SCALAR on x86) and the suite runs each this CPU supports as its own case.
  # vismo_add_highway_test(name source prefix [definitions...])
  function(vismo_add_highway_test name source prefix)
    vismo_add_gtest(${name} SOURCES ${source} LIBS hwy::hwy TEST_PREFIX "${prefix}")
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
    target_compile_definitions(${name} PRIVATE HWY_IS_TEST=1 ${ARGN})
  endfunction()
  vismo_add_highway_test(test_highway_targets test_highway_targets.cc "")
  vismo_add_highway_test(test_highway_trilinear test_highway_trilinear.cc "")
  # The trilinear lanes again with 64-bit pair gathers, the corner fetch that
  # the per-target defaults do not pick on this machine (lane_ops-inl.h).
  # Only this small file is compiled twice: the whole suite per target is
  # the costliest compile of the tests.
  vismo_add_highway_test(test_highway_pair_gathers test_highway_trilinear.cc "PairGathers."
                         VISMO_HWY_CORNER_FETCH=2)
endif()
