# vismo: in-situ ray-casting visualization of scalar fields on Cartesian grids.
cmake_minimum_required(VERSION 3.21)
project(vismo VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "In-situ ray-casting of isosurfaces, slices and volumes")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

option(VISMO_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(VISMO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(VISMO_BUILD_APPS "Build apps/synthetic_spheres" ${PROJECT_IS_TOP_LEVEL})
option(VISMO_WITH_HIGHWAY "Compile the Highway SIMD backend" ON)
option(VISMO_WITH_VE "Compile the VE long-loop backend (also builds with the host compiler)" ON)
option(VISMO_WITH_MPI "Compile the MPI renderer" ON)
option(VISMO_WITH_INSITU "Build the in-situ layer (Renderer, YAML configuration), which needs yaml-cpp" ON)
option(VISMO_INSTALL "Generate vismo's install rules and CMake package" ${PROJECT_IS_TOP_LEVEL})
# The Fortran module (bindings/fortran) when a Fortran compiler is there;
# C++-only users need none.
include(CheckLanguage)
check_language(Fortran)
if(CMAKE_Fortran_COMPILER)
  set(vismo_fortran_default ON)
else()
  set(vismo_fortran_default OFF)
endif()
option(VISMO_WITH_FORTRAN "Compile the Fortran module vismo over the C interface" ${vismo_fortran_default})
if(VISMO_WITH_FORTRAN)
  enable_language(Fortran)
endif()
option(VISMO_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
set(VISMO_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
set(VISMO_BACKEND "highway" CACHE STRING "Default backend: scalar, highway or ve")
set_property(CACHE VISMO_BACKEND PROPERTY STRINGS scalar highway ve)

# What vismo decides only for itself: a parent project that adds it with
# add_subdirectory or FetchContent keeps its own build type, library type and
# flags (tests/subproject checks this). The settings below are variables of
# this directory's scope or cache entries written only when vismo is the top
# level; the sanitizers stay in this directory's scope too.
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
endif()

# Shared by default, static when the parent (or the command line) says
# BUILD_SHARED_LIBS=OFF; without defining BUILD_SHARED_LIBS for anyone else.
if(DEFINED BUILD_SHARED_LIBS)
  set(vismo_shared_default ${BUILD_SHARED_LIBS})
else()
  set(vismo_shared_default ON)
endif()
option(VISMO_BUILD_SHARED "Build vismo as a shared library (default: BUILD_SHARED_LIBS, else ON)"
       ${vismo_shared_default})
if(VISMO_BUILD_SHARED)
  set(VISMO_LIBRARY_TYPE SHARED)
else()
  set(VISMO_LIBRARY_TYPE STATIC)
endif()
# Libraries added below without a type follow the same choice: a normal variable of this
# directory's scope, so a parent's BUILD_SHARED_LIBS (or its absence) stays as it was.
set(BUILD_SHARED_LIBS ${VISMO_BUILD_SHARED})
set(CMAKE_CXX_EXTENSIONS OFF)
# Installed libraries find the vismo libraries they link next to them, so
# that a program linking -lvismo_c (pkg-config) alone runs from the prefix.
# A variable of this directory's scope: a parent's own RPATH stays as it was.
set(CMAKE_INSTALL_RPATH "$ORIGIN")

include(GNUInstallDirs)
include(VismoWarnings)
include(VismoDependencies)

if(VISMO_SANITIZE)
  add_compile_options(-fsanitize=${VISMO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VISMO_SANITIZE})
endif()
# Compile options for the translation units that instantiate the ray-casting kernels (the
# scalar, Highway and VE backends). AddressSanitizer's use-after-scope check keeps every local
# of the kernels' deeply inlined steps in addressable stack slots, and GCC's points-to analysis
# over them is most of their compile time: scene_marcher_highway.cc took 290 s instead of 75 s.
# The kernels keep every other check (bounds of heap and stack, use after free, UB); the rest of
# the code keeps use-after-scope too.
set(VISMO_KERNEL_SANITIZE_OPTIONS "")
if(VISMO_SANITIZE MATCHES "address")
  set(VISMO_KERNEL_SANITIZE_OPTIONS -fno-sanitize-address-use-after-scope)
endif()
# The SIMD targets the Highway code (the backend and the tests of its lanes) is compiled for, each
# dispatched to at run time on a CPU that runs it. all: every target Highway attains (on x86-64
# AVX3, AVX2, SSE4, SSSE3 and the scalar fallback). avx3_scalar: AVX3 and the scalar fallback only.
# The default is all, but avx3_scalar under VISMO_SANITIZE: instrumented, the kernels compile several
# times slower per target, and the errors sanitizers look for (memory, UB) do not depend on the
# target's width; the optimised build tests every target against the scalar reference.
if(VISMO_SANITIZE)
  set(vismo_highway_targets_default avx3_scalar)
else()
  set(vismo_highway_targets_default all)
endif()
set(VISMO_HIGHWAY_TARGETS "${vismo_highway_targets_default}" CACHE STRING
    "SIMD targets of the Highway code: all, or avx3_scalar (the default under VISMO_SANITIZE)")
set_property(CACHE VISMO_HIGHWAY_TARGETS PROPERTY STRINGS all avx3_scalar)
if(VISMO_HIGHWAY_TARGETS STREQUAL "avx3_scalar")
  add_compile_definitions("HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4|HWY_AVX2)")
elseif(NOT VISMO_HIGHWAY_TARGETS STREQUAL "all")
  message(FATAL_ERROR "VISMO_HIGHWAY_TARGETS is '${VISMO_HIGHWAY_TARGETS}': use all or avx3_scalar")
endif()

configure_file(include/vismo/version.hpp.in
               "${PROJECT_BINARY_DIR}/include/vismo/version.hpp" @ONLY)

add_subdirectory(src)
# The C interface (include/vismo/vismo.h) over the in-situ Renderer, and
# the Fortran module over it.
if(VISMO_WITH_INSITU)
  add_subdirectory(bindings/c)
  if(VISMO_WITH_FORTRAN)
    add_subdirectory(bindings/fortran)
  endif()
endif()

if(VISMO_BUILD_APPS OR VISMO_BUILD_TESTS OR VISMO_BUILD_BENCHMARKS)
  add_subdirectory(apps/synthetic_spheres)
endif()
if((VISMO_BUILD_APPS OR VISMO_BUILD_TESTS) AND TARGET vismo::fortran AND VISMO_WITH_MPI)
  add_subdirectory(apps/fortran_demo)
endif()
if((VISMO_BUILD_APPS OR VISMO_BUILD_TESTS) AND TARGET vismo::insitu AND TARGET vismo::mpi)
  add_subdirectory(apps/insitu_demo)
endif()
if(VISMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VISMO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(VISMO_INSTALL)
  include(VismoInstall)
endif()
