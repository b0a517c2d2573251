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

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build vismo as a shared library" ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Installed libraries find the vismo libraries they link next to them, so
# that a program linking -lvismo_c (pkg-config) alone runs from the prefix.
set(CMAKE_INSTALL_RPATH "$ORIGIN")
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(VismoWarnings)
include(VismoDependencies)

if(VISMO_SANITIZE)
  add_compile_options(-fsanitize=${VISMO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${VISMO_SANITIZE})
  # Instrumented, the Highway kernels took over 15 minutes per target set to
  # compile. Sanitizers look for memory and UB errors, which do not depend
  # on the SIMD target: such builds compile AVX-512 (this machine's) and the
  # scalar fallback only; optimised builds test every target.
  add_compile_definitions("HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SSE4|HWY_AVX2)")
endif()

configure_file(include/vismo/version.hpp.in
               "${PROJECT_BINARY_DIR}/include/vismo/version.hpp" @ONLY)

add_subdirectory(src)
# The C interface (include/vismo/vismo.h) over the in-situ Renderer, and
# the Fortran module over it.
add_subdirectory(bindings/c)
if(VISMO_WITH_FORTRAN)
  add_subdirectory(bindings/fortran)
endif()

if(VISMO_BUILD_APPS OR VISMO_BUILD_TESTS OR VISMO_BUILD_BENCHMARKS)
  add_subdirectory(apps/synthetic_spheres)
endif()
if((VISMO_BUILD_APPS OR VISMO_BUILD_TESTS) AND VISMO_WITH_FORTRAN AND VISMO_WITH_MPI)
  add_subdirectory(apps/fortran_demo)
endif()
if(VISMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(VISMO_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(VismoInstall)
