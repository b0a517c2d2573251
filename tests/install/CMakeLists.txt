# A CTest test that installs the built vismo into a staging prefix and builds and runs a separate
# consumer project against it with find_package(vismo), as a user of the installed package would.
add_test(NAME install_consumer
         COMMAND ${CMAKE_COMMAND}
                 -DVISMO_BUILD_DIR=${PROJECT_BINARY_DIR}
                 -DVISMO_VERSION=${PROJECT_VERSION}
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
# Configuring and building a project takes a while; it must not run alongside itself.
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install RESOURCE_LOCK vismo_install_staging)
