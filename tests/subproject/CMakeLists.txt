# CTest tests that configure vismo inside a tiny parent project, through add_subdirectory and
# through FetchContent, and check that vismo leaves the parent's settings as they were
# (parent/CMakeLists.txt lists what is checked). Configure only: nothing is compiled.
# Each way once, with vismo's optional parts on through add_subdirectory and with the in-situ layer
# and MPI off through FetchContent (a configure with MPI's compiler checks is the slow part).
foreach(how_variant add_subdirectory:default fetchcontent:lean)
  string(REPLACE ":" ";" how_variant "${how_variant}")
  list(GET how_variant 0 how)
  list(GET how_variant 1 variant)
  add_test(NAME subproject_${how}
           COMMAND ${CMAKE_COMMAND}
                   -DVISMO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DPARENT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/parent
                   -DPARENT_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/parent-${how}
                   -DHOW=${how}
                   -DVARIANT=${variant}
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_parent.cmake)
  set_tests_properties(subproject_${how} PROPERTIES TIMEOUT 300 LABELS install)
endforeach()
