# A tiny parent project that takes in vismo as a subproject (add_subdirectory or FetchContent, by
# -DHOW=...) and fails to configure when vismo changed any of the parent's own settings.
cmake_minimum_required(VERSION 3.21)
project(vismo_parent LANGUAGES CXX)

if(NOT VISMO_SOURCE_DIR)
  message(FATAL_ERROR "parent: -DVISMO_SOURCE_DIR=... is required")
endif()

# What the parent has before vismo comes in.
set(watched CMAKE_BUILD_TYPE CMAKE_CXX_FLAGS CMAKE_EXE_LINKER_FLAGS CMAKE_SHARED_LINKER_FLAGS
            CMAKE_POSITION_INDEPENDENT_CODE BUILD_SHARED_LIBS CMAKE_EXPORT_COMPILE_COMMANDS
            CMAKE_CXX_EXTENSIONS)
foreach(var ${watched})
  set(before_${var} "${${var}}")
  if(DEFINED CACHE{${var}})
    set(before_cache_${var} "$CACHE{${var}}")
  else()
    set(before_cache_${var} "<undefined>")
  endif()
endforeach()

if(HOW STREQUAL "fetchcontent")
  include(FetchContent)
  FetchContent_Declare(vismo SOURCE_DIR "${VISMO_SOURCE_DIR}")
  FetchContent_MakeAvailable(vismo)
else()
  add_subdirectory("${VISMO_SOURCE_DIR}" vismo)
endif()

set(problems "")
foreach(var ${watched})
  if(NOT "${${var}}" STREQUAL "${before_${var}}")
    string(APPEND problems "\n  ${var} was '${before_${var}}', is '${${var}}'")
  endif()
  if(DEFINED CACHE{${var}})
    set(after_cache "$CACHE{${var}}")
  else()
    set(after_cache "<undefined>")
  endif()
  if(NOT "${after_cache}" STREQUAL "${before_cache_${var}}")
    string(APPEND problems "\n  cache entry ${var} was '${before_cache_${var}}', is '${after_cache}'")
  endif()
endforeach()
# Flags vismo adds for its own targets (sanitizers, warnings) stay below its directory.
foreach(property COMPILE_OPTIONS COMPILE_DEFINITIONS LINK_OPTIONS INCLUDE_DIRECTORIES)
  get_directory_property(value ${property})
  if(value)
    string(APPEND problems "\n  the parent's directory property ${property} became '${value}'")
  endif()
endforeach()
# The library is there, spelled as installed users spell it; vismo's tests, benchmarks and app are
# not built for the parent.
if(NOT TARGET vismo::vismo)
  string(APPEND problems "\n  no target vismo::vismo")
endif()
foreach(target test_smoke synthetic_spheres bench_marching)
  if(TARGET ${target})
    string(APPEND problems "\n  vismo's ${target} is built for the parent")
  endif()
endforeach()
# yaml-cpp is looked for only when the in-situ layer is built.
if(NOT EXPECT_INSITU AND (TARGET vismo::insitu OR DEFINED CACHE{yaml-cpp_DIR}))
  string(APPEND problems "\n  yaml-cpp was looked for although VISMO_WITH_INSITU is OFF")
endif()
if(EXPECT_INSITU AND NOT (TARGET vismo::insitu AND DEFINED CACHE{yaml-cpp_DIR}))
  string(APPEND problems "\n  VISMO_WITH_INSITU is ON but vismo::insitu or yaml-cpp is missing")
endif()

if(problems)
  message(FATAL_ERROR "parent: vismo changed the parent's settings:${problems}")
endif()

add_executable(vismo_parent_app main.cpp)
target_link_libraries(vismo_parent_app PRIVATE vismo::vismo)
