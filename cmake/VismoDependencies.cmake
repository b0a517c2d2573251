# Finds vismo's dependencies from Debian 12 packages, naming the package to
# install when one is missing (scripts/install_deps.sh installs all of them).
include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)
find_package(Threads REQUIRED)

macro(vismo_missing what debian_package)
  message(FATAL_ERROR
    "vismo: ${what} was not found. On Debian 12 install it with\n"
    "    apt-get install ${debian_package}\n"
    "or run scripts/install_deps.sh, which installs every dependency.")
endmacro()

# OpenImageIO 2.4: Debian's CMake config references tools and OpenCV headers
# that are not installed with libopenimageio-dev, so use its pkg-config file.
if(NOT PkgConfig_FOUND)
  vismo_missing("pkg-config" "pkg-config")
endif()
pkg_check_modules(OIIO QUIET IMPORTED_TARGET OpenImageIO)
if(NOT OIIO_FOUND)
  vismo_missing("OpenImageIO (pkg-config module OpenImageIO)" "libopenimageio-dev")
endif()

if(VISMO_WITH_HIGHWAY)
  # Debian patched a CMake config into Highway 1.0.3; keep pkg-config as fallback.
  find_package(hwy CONFIG QUIET)
  if(NOT TARGET hwy::hwy)
    pkg_check_modules(HWY QUIET IMPORTED_TARGET libhwy)
    if(HWY_FOUND)
      add_library(hwy::hwy ALIAS PkgConfig::HWY)
    else()
      vismo_missing("Highway (libhwy)" "libhwy-dev")
    endif()
  endif()
endif()

if(VISMO_WITH_MPI)
  # C for the C interface's MPI_Comm entry points (bindings/c).
  find_package(MPI QUIET COMPONENTS C CXX)
  if(NOT MPI_CXX_FOUND OR NOT MPI_C_FOUND)
    vismo_missing("MPI for C and C++" "libopenmpi-dev openmpi-bin")
  endif()
endif()

# yaml-cpp only for the in-situ layer's configuration files: a parent that
# turns VISMO_WITH_INSITU off needs none.
if(VISMO_WITH_INSITU)
  find_package(yaml-cpp CONFIG QUIET)
  if(NOT TARGET yaml-cpp)
    vismo_missing("yaml-cpp" "libyaml-cpp-dev")
  endif()
endif()

if(VISMO_BUILD_TESTS)
  find_package(GTest CONFIG QUIET)
  if(NOT TARGET GTest::gtest)
    vismo_missing("GoogleTest" "libgtest-dev")
  endif()
endif()

if(VISMO_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG QUIET)
  if(NOT TARGET benchmark::benchmark)
    vismo_missing("Google Benchmark" "libbenchmark-dev")
  endif()
endif()
