# Run by the public_headers test (cmake -P). Every file under the public
# include folders must be a listed public header (cmake/VismoPublicHeaders.cmake),
# may include no vismo header that is not, and must compile on its own with
# only the public include folders on the path: no internal header is
# reachable from it.
# HEADERS: the public headers of this build's components, compiled;
# ALL_HEADERS: those of every component, which the folders may hold.
cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
foreach(var HEADERS ALL_HEADERS PUBLIC_ROOTS CXX_COMPILER C_COMPILER WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "check_public_headers.cmake: -D${var}=... is required")
  endif()
endforeach()
# Lists travel as comma-separated strings.
foreach(var HEADERS ALL_HEADERS MPI_HEADERS PUBLIC_ROOTS MPI_INCLUDE_DIRS)
  string(REPLACE "," ";" ${var} "${${var}}")
endforeach()
set(listed ${HEADERS})
set(failures "")

# The file of each listed header, and every file the public folders hold.
set(present "")
foreach(root ${PUBLIC_ROOTS})
  file(GLOB_RECURSE files RELATIVE "${root}" "${root}/*")
  foreach(name ${files})
    string(REGEX REPLACE "\\.in$" "" name "${name}")
    list(APPEND present "${name}")
    if(NOT name IN_LIST ALL_HEADERS)
      string(APPEND failures "\n  ${root}/${name}: not a public header (list it in "
                             "cmake/VismoPublicHeaders.cmake, or move it to src/include/vismo/detail)")
    endif()
    set(path_of_${name} "${root}/${name}")
  endforeach()
endforeach()

# Compiles `source` with `compiler` and `flags`; records a failure naming `header`.
function(compile_alone header compiler language source)
  set(include_flags "")
  foreach(dir ${PUBLIC_ROOTS})
    list(APPEND include_flags "-I${dir}")
  endforeach()
  # Further folders (MPI's) are system headers, whose warnings are not vismo's.
  foreach(dir ${ARGN})
    list(APPEND include_flags -isystem "${dir}")
  endforeach()
  if(language STREQUAL "C")
    set(standard -std=c99)
  else()
    set(standard -std=c++17)
  endif()
  execute_process(COMMAND ${compiler} ${standard} -fsyntax-only -Wall -Wextra -Wpedantic -Werror ${include_flags}
                          "${source}"
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    set(failures "${failures}\n  ${header} (${language}, alone): ${out}${err}" PARENT_SCOPE)
  endif()
endfunction()

file(MAKE_DIRECTORY "${WORK_DIR}")
foreach(header ${listed})
  if(NOT DEFINED path_of_${header})
    string(APPEND failures "\n  ${header}: listed but in no public include folder")
    continue()
  endif()
  # Its own includes of vismo headers must name public ones.
  file(STRINGS "${path_of_${header}}" includes REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"]vismo/")
  foreach(line ${includes})
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*" "\\1" included "${line}")
    if(NOT included IN_LIST ALL_HEADERS)
      string(APPEND failures "\n  ${header}: includes ${included}, which is not a public header")
    endif()
  endforeach()
  set(extra_dirs "")
  if(header IN_LIST MPI_HEADERS)
    set(extra_dirs ${MPI_INCLUDE_DIRS})
  endif()
  string(MAKE_C_IDENTIFIER "${header}" stem)
  set(source "${WORK_DIR}/${stem}.cpp")
  file(WRITE "${source}" "#include \"${header}\"\n")
  compile_alone(${header} "${CXX_COMPILER}" CXX "${source}" ${extra_dirs})
  if(header MATCHES "\\.h$")
    set(source "${WORK_DIR}/${stem}.c")
    file(WRITE "${source}" "#include \"${header}\"\n")
    compile_alone(${header} "${C_COMPILER}" C "${source}" ${extra_dirs})
  endif()
endforeach()

list(LENGTH listed count)
if(failures)
  message(FATAL_ERROR "public_headers: ${failures}")
endif()
message(STATUS "public_headers: ${count} headers, each self-contained and public-only")
