# Run by the install_consumer tests (cmake -P): installs a build tree into a staging prefix, checks
# that the installed headers stay free of the optional dependencies, then configures, builds and runs
# tests/install/consumer against that prefix with the same generator and compiler.
foreach(var VISMO_BUILD_DIR VISMO_VERSION STAGING_DIR CONSUMER_SOURCE_DIR CONSUMER_BINARY_DIR GENERATOR CXX_COMPILER
            PUBLIC_FILES CORE_HEADERS)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_consumer.cmake: -D${var}=... is required")
  endif()
endforeach()

# Runs a command, failing the test with its output when it fails.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "install_consumer: ${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "install_consumer: ${what}: ok")
endfunction()

file(REMOVE_RECURSE "${STAGING_DIR}" "${CONSUMER_BINARY_DIR}")

set(config_args)
if(BUILD_TYPE)
  set(config_args --config ${BUILD_TYPE})
endif()

set(make_program_arg)
if(MAKE_PROGRAM)
  set(make_program_arg "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()

# With VISMO_SOURCE_DIR, first build the library alone as a static library into VISMO_BUILD_DIR: a
# static package must bring its private dependencies (OpenImageIO, Threads) to the consumer.
if(VISMO_SOURCE_DIR)
  file(REMOVE_RECURSE "${VISMO_BUILD_DIR}")
  # One Highway target (the compiler's baseline) instead of every attainable one, and no VE backend:
  # packaging depends on neither (the VE objects bring no dependency; Highway's, which the package
  # must recreate, is there with one target as with five), the suite's own build tests both, and
  # their kernels are most of the library's compile time.
  # Not optimised (-O0): the package's configuration-specific files are those of BUILD_TYPE all the
  # same, and the kernels compile in half the time of -O1; the consumer renders
  # one small image.
  set(optimisation_arg)
  if(BUILD_TYPE STREQUAL "Release")
    set(optimisation_arg "-DCMAKE_CXX_FLAGS_RELEASE=-O0 -DNDEBUG")
  endif()
  run_step("configure a static vismo"
           ${CMAKE_COMMAND} -S "${VISMO_SOURCE_DIR}" -B "${VISMO_BUILD_DIR}" -G "${GENERATOR}" ${make_program_arg}
           "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" -DBUILD_SHARED_LIBS=OFF
           -DCMAKE_CXX_FLAGS=-DHWY_COMPILE_ONLY_STATIC -DVISMO_WITH_VE=OFF ${optimisation_arg}
           -DVISMO_BUILD_TESTS=OFF -DVISMO_BUILD_BENCHMARKS=OFF -DVISMO_BUILD_APPS=OFF
           "-DVISMO_SANITIZE=${SANITIZE}" "-DVISMO_WARNINGS_AS_ERRORS=${WARNINGS_AS_ERRORS}")
  # Everything the install step installs (the library and, with MPI, the vismo::mpi component).
  run_step("build a static vismo" ${CMAKE_COMMAND} --build "${VISMO_BUILD_DIR}" ${config_args})
endif()

run_step("cmake --install into ${STAGING_DIR}"
         ${CMAKE_COMMAND} --install "${VISMO_BUILD_DIR}" --prefix "${STAGING_DIR}" ${config_args})

# The public headers promise to know nothing of Highway, MPI, yaml-cpp or OpenImageIO (those live in
# backends/ and src/), so that a user needs none of them to compile against vismo.
foreach(required vismo/vismo.hpp vismo/version.hpp vismo/field.hpp)
  if(NOT EXISTS "${STAGING_DIR}/include/${required}")
    message(FATAL_ERROR "install_consumer: ${required} was not installed")
  endif()
endforeach()
# The optional MPI component (vismo::mpi, headers under vismo/mpi/) is the one place that includes
# mpi.h; no core header may include it.
file(GLOB_RECURSE installed_headers "${STAGING_DIR}/include/*")
list(FILTER installed_headers EXCLUDE REGEX "/include/vismo/mpi/")
set(forbidden_include "^[ \t]*#[ \t]*include[ \t]*[<\"](hwy/|mpi\\.h|mpi/|mpi\\+\\+|openmpi/|yaml-cpp/|OpenImageIO/|vismo/mpi/)")
set(offenders "")
foreach(header ${installed_headers})
  file(STRINGS "${header}" hits REGEX "${forbidden_include}")
  if(hits)
    string(APPEND offenders "\n  ${header}: ${hits}")
  endif()
endforeach()
if(offenders)
  message(FATAL_ERROR "install_consumer: installed headers include optional dependencies:${offenders}")
endif()
list(LENGTH installed_headers header_count)
message(STATUS "install_consumer: ${header_count} installed headers free of Highway, MPI, yaml-cpp, OpenImageIO")

# include/ holds the public headers (cmake/VismoPublicHeaders.cmake) and nothing else: no internal
# header (src/include/vismo/detail) is installed, and every core header is.
cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
string(REPLACE "," ";" public_files "${PUBLIC_FILES}")
string(REPLACE "," ";" core_headers "${CORE_HEADERS}")
file(GLOB_RECURSE installed_files RELATIVE "${STAGING_DIR}/include" "${STAGING_DIR}/include/*")
# The entries of list variable `names` that list variable `allowed` lacks, one line each.
function(paths_outside out names allowed)
  set(lines "")
  foreach(name ${${names}})
    if(NOT name IN_LIST ${allowed})
      string(APPEND lines "\n  include/${name}")
    endif()
  endforeach()
  set(${out} "${lines}" PARENT_SCOPE)
endfunction()
paths_outside(not_public installed_files public_files)
if(not_public)
  message(FATAL_ERROR "install_consumer: installed files that are not public headers:${not_public}")
endif()
paths_outside(missing core_headers installed_files)
if(missing)
  message(FATAL_ERROR "install_consumer: public headers not installed:${missing}")
endif()
list(LENGTH installed_files file_count)
message(STATUS "install_consumer: include/ holds ${file_count} files, all public")

# A sanitized libvismo needs the sanitizer runtime in the executable that loads it, so the consumer is
# compiled and linked with the same -fsanitize flags as the build under test.
set(consumer_flags "")
if(SANITIZE)
  set(consumer_flags "-fsanitize=${SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all")
endif()
run_step("configure the consumer"
         ${CMAKE_COMMAND} -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BINARY_DIR}" -G "${GENERATOR}"
         ${make_program_arg}
         "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
         "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
         "-DCMAKE_PREFIX_PATH=${STAGING_DIR}"
         "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF"
         "-DCMAKE_CXX_FLAGS=${consumer_flags}"
         "-DCMAKE_EXE_LINKER_FLAGS=${consumer_flags}"
         "-DCONSUMER_WARNINGS_AS_ERRORS=${WARNINGS_AS_ERRORS}"
         "-DEXPECTED_VISMO_VERSION=${VISMO_VERSION}")

# The package must have come from the staging prefix, not from a system-wide install.
file(STRINGS "${CONSUMER_BINARY_DIR}/CMakeCache.txt" vismo_dir_line REGEX "^vismo_DIR:")
string(REGEX REPLACE "^vismo_DIR:[A-Z]+=" "" vismo_dir "${vismo_dir_line}")
file(REAL_PATH "${STAGING_DIR}" staging_real)
file(REAL_PATH "${vismo_dir}" vismo_dir_real)
string(FIND "${vismo_dir_real}" "${staging_real}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "install_consumer: found vismo at '${vismo_dir}', not in the staging prefix ${STAGING_DIR}")
endif()

run_step("build the consumer" ${CMAKE_COMMAND} --build "${CONSUMER_BINARY_DIR}" ${config_args})

file(GLOB_RECURSE consumer_exe "${CONSUMER_BINARY_DIR}/vismo_consumer" "${CONSUMER_BINARY_DIR}/*/vismo_consumer")
list(GET consumer_exe 0 consumer_exe)
execute_process(COMMAND "${consumer_exe}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "install_consumer: ${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "vismo consumer: ok")
  message(FATAL_ERROR "install_consumer: the consumer failed (${rc}):\n${out}\n${err}")
endif()

# The C interface and the Fortran module, as the codes they serve build: a plain Makefile with
# pkg-config (vismo.pc, vismo-fortran.pc) for a C and a Fortran program, and a Fortran CMake project
# with find_package(vismo COMPONENTS fortran). With the shared library only: the static package's
# CMake side is what install_consumer_static checks.
if(NOT VISMO_SOURCE_DIR AND EXISTS "${STAGING_DIR}/include/vismo/vismo.h")
  file(GLOB_RECURSE pc_files "${STAGING_DIR}/*/pkgconfig/vismo.pc")
  list(GET pc_files 0 pc_file)
  get_filename_component(pc_dir "${pc_file}" DIRECTORY)
  set(make_dir "${CONSUMER_BINARY_DIR}/make")
  file(MAKE_DIRECTORY "${make_dir}")
  get_filename_component(install_tests_dir "${CONSUMER_SOURCE_DIR}" DIRECTORY)
  set(targets c_consumer)
  if(EXISTS "${pc_dir}/vismo-fortran.pc")
    list(APPEND targets fortran_consumer)
  endif()
  run_step("make ${targets} with pkg-config"
           ${CMAKE_COMMAND} -E env "PKG_CONFIG_PATH=${pc_dir}"
           make -C "${make_dir}" -f "${install_tests_dir}/consumer_make/Makefile"
           "SRC_DIR=${install_tests_dir}/consumer_make" "EXTRA_FLAGS=${consumer_flags}" ${targets})
  foreach(program ${targets})
    execute_process(COMMAND "${make_dir}/${program}" WORKING_DIRECTORY "${make_dir}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    message(STATUS "install_consumer: ${out}")
    if(NOT rc EQUAL 0 OR NOT out MATCHES "consumer: ok")
      message(FATAL_ERROR "install_consumer: ${program} failed (${rc}):\n${out}\n${err}")
    endif()
  endforeach()

  if(EXISTS "${pc_dir}/vismo-fortran.pc")
    set(fortran_dir "${CONSUMER_BINARY_DIR}/fortran")
    run_step("configure the Fortran consumer"
             ${CMAKE_COMMAND} -S "${install_tests_dir}/consumer_fortran" -B "${fortran_dir}" -G "${GENERATOR}"
             ${make_program_arg} "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_PREFIX_PATH=${STAGING_DIR}"
             "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF" "-DCMAKE_Fortran_FLAGS=${consumer_flags}"
             "-DCMAKE_EXE_LINKER_FLAGS=${consumer_flags}" "-DCONSUMER_WARNINGS_AS_ERRORS=${WARNINGS_AS_ERRORS}")
    run_step("build the Fortran consumer" ${CMAKE_COMMAND} --build "${fortran_dir}" ${config_args})
    execute_process(COMMAND "${fortran_dir}/vismo_fortran_consumer" WORKING_DIRECTORY "${fortran_dir}"
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    message(STATUS "install_consumer: ${out}")
    if(NOT rc EQUAL 0 OR NOT out MATCHES "vismo fortran consumer: ok")
      message(FATAL_ERROR "install_consumer: the Fortran consumer failed (${rc}):\n${out}\n${err}")
    endif()

    # The Fortran demo's own Makefile (mpifort and pkg-config), as its README line builds it; the
    # fortran_demo tests run the CMake-built one.
    get_filename_component(demo_source "${install_tests_dir}/../../apps/fortran_demo" ABSOLUTE)
    find_program(MPIFORT mpifort)
    if(MPIFORT AND EXISTS "${demo_source}/Makefile")
      set(demo_dir "${CONSUMER_BINARY_DIR}/fortran_demo")
      file(MAKE_DIRECTORY "${demo_dir}")
      run_step("make the Fortran demo with pkg-config"
               ${CMAKE_COMMAND} -E env "PKG_CONFIG_PATH=${pc_dir}"
               make -C "${demo_dir}" -f "${demo_source}/Makefile" "SRC_DIR=${demo_source}"
               "EXTRA_FLAGS=${consumer_flags}")
      if(NOT EXISTS "${demo_dir}/fortran_demo")
        message(FATAL_ERROR "install_consumer: the demo's Makefile made no ${demo_dir}/fortran_demo")
      endif()
    endif()
  endif()
endif()
