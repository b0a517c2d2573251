# CTest tests that configure vismo inside a tiny parent project, once through add_subdirectory and
# once through FetchContent, and check that vismo leaves the parent's settings as they were
# (parent/CMakeLists.txt lists what is checked). Configure only: nothing is compiled.
foreach(how add_subdirectory fetchcontent)
  add_test(NAME subproject_${how}
           COMMAND ${CMAKE_COMMAND}
                   -DVISMO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DPARENT_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/parent
                   -DPARENT_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/parent-${how}
                   -DHOW=${how}
                   -DGENERATOR=${CMAKE_GENERATOR}
                   -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                   -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_parent.cmake)
  set_tests_properties(subproject_${how} PROPERTIES TIMEOUT 300 LABELS install)
endforeach()
