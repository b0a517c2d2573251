# Only where vismo generates install rules (VISMO_INSTALL, on when it is the top-level project).
if(NOT VISMO_INSTALL)
  return()
endif()
# What include/ may hold once installed, and what it must.
include(VismoPublicHeaders)
set(public_files ${VISMO_PUBLIC_HEADERS} ${VISMO_PUBLIC_HEADERS_C} ${VISMO_PUBLIC_HEADERS_MPI}
    ${VISMO_PUBLIC_HEADERS_C_MPI} ${VISMO_PUBLIC_FORTRAN_MODULES})
string(REPLACE ";" "," public_files "${public_files}")
string(REPLACE ";" "," core_headers "${VISMO_PUBLIC_HEADERS}")
# A CTest test that installs the built vismo into a staging prefix and builds and runs a separate
# consumer project against it with find_package(vismo), as a user of the installed package would.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DVISMO_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DVISMO_VERSION=${PROJECT_VERSION}
                 "-DPUBLIC_FILES=${public_files}" "-DCORE_HEADERS=${core_headers}"
                 -DSTAGING_DIR=${CMAKE_CURRENT_BINARY_DIR}/staging
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-build
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=$<CONFIG>
                 -DSANITIZE=${VISMO_SANITIZE}
                 -DWARNINGS_AS_ERRORS=${VISMO_WARNINGS_AS_ERRORS}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
# The same with vismo built as a static library (BUILD_SHARED_LIBS=OFF), whose package must recreate
# its private dependencies; the library alone is built for it, in its own tree. Packaging does not
# depend on sanitizers, and rebuilding the library with them costs minutes: optimised suites only.
if(NOT VISMO_SANITIZE)
add_test(NAME install_consumer_static
         COMMAND ${CMAKE_COMMAND}
                 -DVISMO_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DVISMO_BUILD_DIR=${CMAKE_CURRENT_BINARY_DIR}/static-build
                 -DVISMO_VERSION=${PROJECT_VERSION}
                 "-DPUBLIC_FILES=${public_files}" "-DCORE_HEADERS=${core_headers}"
                 -DSTAGING_DIR=${CMAKE_CURRENT_BINARY_DIR}/static-staging
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -DCONSUMER_BINARY_DIR=${CMAKE_CURRENT_BINARY_DIR}/static-consumer-build
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DBUILD_TYPE=$<CONFIG>
                 -DSANITIZE=${VISMO_SANITIZE}
                 -DWARNINGS_AS_ERRORS=${VISMO_WARNINGS_AS_ERRORS}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
# The longest test of the suite (it builds the library again): COST has ctest -j start it first,
# in a fresh build tree too (later runs order by the times ctest recorded), so the other tests
# run beside it instead of after it.
set_tests_properties(install_consumer_static PROPERTIES TIMEOUT 900 LABELS install RESOURCE_LOCK vismo_install
                     COST 1000)
endif()
# Configuring and building projects takes a while: one at a time.
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900 LABELS install RESOURCE_LOCK vismo_install COST 100)
