# The GoogleTest suite. Every tests/test_*.cpp is one executable whose tests
# CTest lists one by one; subfolders with a CMakeLists.txt add their own
# (backends, MPI, installation).
include(GoogleTest)

# Every test executable can run with floating-point traps armed
# (VISMO_TRAP_FP=1, fp_trap_environment.cpp); those that vismo_add_gtest is
# told TRAP_FP run so.
add_library(vismo_fp_trap_environment OBJECT fp_trap_environment.cpp)
vismo_set_warnings(vismo_fp_trap_environment)

# GoogleTest's and the standard library's headers, parsed once for every gtest executable: about a
# second of CPU of each test object's compile (a fifth to a third of it). Off under a compiler
# launcher: ccache does not cache objects compiled with a precompiled header (not without sloppiness
# settings), and a warm cache saves more than the header does.
set(vismo_test_pch_default ON)
if(CMAKE_CXX_COMPILER_LAUNCHER)
  set(vismo_test_pch_default OFF)
endif()
option(VISMO_TEST_PCH "Compile the gtest executables with a shared precompiled header" ${vismo_test_pch_default})
if(VISMO_TEST_PCH)
  add_library(vismo_test_headers OBJECT precompiled_headers.cpp)
  target_link_libraries(vismo_test_headers PRIVATE GTest::gtest)
  target_compile_features(vismo_test_headers PRIVATE cxx_std_20)
  vismo_set_warnings(vismo_test_headers)
  target_precompile_headers(vismo_test_headers PRIVATE <gtest/gtest.h> <algorithm> <cmath> <cstdint> <limits>
                            <random> <string> <vector>)
endif()

# Each gtest case its own CTest test (a failure names its case; ctest spreads the cases over the
# cores), or, OFF, each executable one test running all its cases: under the sanitizers an
# executable takes about 0.2 s to start and exit, which per case was some 100 s of the sanitizer
# pass's test time (docs/performance.md, "The test suite"). The cases are the same either way.
option(VISMO_TEST_EACH_CASE "Register every gtest case as its own CTest test (OFF: one per executable)" ON)

# vismo_add_gtest(name SOURCES ... [LIBS ...] [TEST_PREFIX prefix] [TRAP_FP]): a test executable
# registered with CTest, its tests named with the prefix (where two executables run the same
# tests). TRAP_FP: its tests run with FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW trapping, named
# TrappedFp.*: no vismo call may raise one (a host simulation built with -ffpe-trap would die of
# SIGFPE). Traps change no result, only stop at the first exception, so these tests check the
# same images and values as they would untrapped, and run once.
function(vismo_add_gtest name)
  cmake_parse_arguments(ARG "TRAP_FP" "TEST_PREFIX" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES} $<TARGET_OBJECTS:vismo_fp_trap_environment>)
  target_link_libraries(${name} PRIVATE vismo::vismo vismo_spheres GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_features(${name} PRIVATE cxx_std_20)
  vismo_set_warnings(${name})
  if(VISMO_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM vismo_test_headers)
  endif()
  set(prefix "${ARG_TEST_PREFIX}")
  set(properties TIMEOUT 300)
  if(ARG_TRAP_FP)
    set(prefix "TrappedFp.${prefix}")
    list(APPEND properties ENVIRONMENT "VISMO_TRAP_FP=1")
  endif()
  if(VISMO_TEST_EACH_CASE)
    gtest_discover_tests(${name} TEST_PREFIX "${prefix}" DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  else()
    add_test(NAME "${prefix}${name}" COMMAND ${name})
    set_tests_properties("${prefix}${name}" PROPERTIES ${properties} TIMEOUT 900)
  endif()
endfunction()

# Rendering (isosurfaces, slices, volumes, mixed scenes, stepping, hit arithmetic, extremes,
# threads), bad input on its way to its error (keys, limits, non-finite and overflowing nodes,
# cameras, colormaps, the survey, the slab test): trapped. Statistics and compositing in
# tests/mpi, backends in tests/backends.
set(VISMO_TRAPPED_TESTS test_smoke test_volume test_extremes test_adaptive_stepping test_exact_mode
    test_hit_arithmetic test_quadratic_correction test_threads test_errors test_slices test_limits
    test_block_table test_slab test_camera test_colormap test_field test_field_set test_fuzz_render
    test_bands test_automatic_step test_automatic_step_rule)

file(GLOB VISMO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${VISMO_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  # Only the image tests read files back (through OpenImageIO); the others
  # start without it (see src/image_io_loader.cpp).
  set(trap "")
  if(name IN_LIST VISMO_TRAPPED_TESTS)
    set(trap TRAP_FP)
  endif()
  if(name MATCHES "^test_image_io")
    vismo_add_gtest(${name} SOURCES ${source} LIBS PkgConfig::OIIO ${trap})
  else()
    vismo_add_gtest(${name} SOURCES ${source} ${trap})
  endif()
endforeach()

# The frame's internals (src/frame) it checks directly.
target_include_directories(test_survey_cache PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(test_band_pipeline PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(test_automatic_step_rule PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(test_decomposition PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_include_directories(test_volume PRIVATE ${PROJECT_SOURCE_DIR}/src)

file(GLOB VISMO_TEST_SUBDIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${VISMO_TEST_SUBDIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
