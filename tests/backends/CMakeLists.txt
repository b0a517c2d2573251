# Differential tests of the lane-ops backends against the scalar reference,
# and the Highway backend once per SIMD target this machine can run.
vismo_add_gtest(test_backend_differential SOURCES test_backend_differential.cpp)
target_include_directories(test_backend_differential PRIVATE ${PROJECT_SOURCE_DIR}/src)
vismo_add_gtest(test_backend_end_to_end SOURCES test_backend_end_to_end.cpp)
vismo_trap_fp(test_backend_end_to_end)

if(VISMO_WITH_HIGHWAY)
  # options.backend scalar runs no Highway code (Highway's dispatch hook).
  vismo_add_gtest(test_backend_isolation SOURCES test_backend_isolation.cc LIBS hwy::hwy)

  # HWY_IS_TEST compiles every attainable target (AVX3, AVX2, SSE4, SSSE3,
  # SCALAR on x86) and the suite runs each this CPU supports as its own case.
  vismo_add_gtest(test_highway_targets SOURCES test_highway_targets.cc LIBS hwy::hwy)
  target_include_directories(test_highway_targets PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(test_highway_targets PRIVATE HWY_IS_TEST=1)

  # The lane checks again with 64-bit pair gathers, the corner fetch that the
  # per-target defaults do not pick on this machine (lane_ops-inl.h).
  add_executable(test_highway_pair_gathers test_highway_targets.cc)
  target_link_libraries(test_highway_pair_gathers PRIVATE vismo::vismo vismo_spheres GTest::gtest
                                                          GTest::gtest_main hwy::hwy)
  target_include_directories(test_highway_pair_gathers PRIVATE ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src
                                                                ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(test_highway_pair_gathers PRIVATE HWY_IS_TEST=1 VISMO_HWY_CORNER_FETCH=2)
  target_compile_features(test_highway_pair_gathers PRIVATE cxx_std_20)
  vismo_set_warnings(test_highway_pair_gathers)
  gtest_discover_tests(test_highway_pair_gathers TEST_PREFIX "PairGathers." TEST_FILTER "*Trilinear*"
                       DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
