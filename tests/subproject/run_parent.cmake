# Run by the subproject tests (cmake -P): configures tests/subproject/parent, with vismo's optional
# parts on (VARIANT default) or with the in-situ layer and MPI off (VARIANT lean; without VARIANT,
# both in turn), and checks what the generated build would install.
foreach(var VISMO_SOURCE_DIR PARENT_SOURCE_DIR PARENT_BINARY_DIR HOW GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var} OR "${${var}}" STREQUAL "")
    message(FATAL_ERROR "run_parent.cmake: -D${var}=... is required")
  endif()
endforeach()
set(make_program_arg)
if(MAKE_PROGRAM)
  set(make_program_arg "-DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM}")
endif()

# variant name, then the cache settings the parent passes down to vismo (comma-separated)
set(variants "default" "lean:-DVISMO_WITH_INSITU=OFF,-DVISMO_WITH_MPI=OFF")
foreach(variant ${variants})
  string(REGEX REPLACE "[:,]" ";" parts "${variant}")
  list(POP_FRONT parts name)
  if(VARIANT AND NOT name STREQUAL VARIANT)
    continue()
  endif()
  set(configured TRUE)
  set(binary_dir "${PARENT_BINARY_DIR}/${name}")
  set(expect_insitu ON)
  if(name STREQUAL "lean")
    set(expect_insitu OFF)
  endif()
  file(REMOVE_RECURSE "${binary_dir}")
  # The parent passes sanitizer flags and asks for no build type: neither may come back changed.
  execute_process(
    COMMAND ${CMAKE_COMMAND} -S "${PARENT_SOURCE_DIR}" -B "${binary_dir}" -G "${GENERATOR}" ${make_program_arg}
            "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DVISMO_SOURCE_DIR=${VISMO_SOURCE_DIR}" "-DHOW=${HOW}"
            "-DEXPECT_INSITU=${expect_insitu}"
            -DVISMO_SANITIZE=address,undefined ${parts}
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "subproject (${HOW}, ${name}): configuring the parent failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "subproject (${HOW}, ${name}): the parent configured, its settings untouched")

  # VISMO_INSTALL is off below a parent unless it asks: vismo's package must not be among what the
  # parent's `cmake --install` would install.
  file(GLOB_RECURSE install_scripts "${binary_dir}/*cmake_install.cmake")
  foreach(script ${install_scripts})
    file(STRINGS "${script}" hits REGEX "vismoTargets|vismoConfig|include/vismo")
    if(hits)
      message(FATAL_ERROR "subproject (${HOW}, ${name}): ${script} installs vismo: ${hits}")
    endif()
  endforeach()
endforeach()
if(NOT configured)
  message(FATAL_ERROR "run_parent.cmake: no variant named '${VARIANT}'")
endif()
