# The synthetic_spheres flags and --json keys are a contract that other
# tools read: a small render through the app must print one JSON object
# holding every key, with the counts that must add up.
if(TARGET synthetic_spheres)
  add_test(NAME synthetic_spheres_json_keys
           COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:synthetic_spheres>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_keys.cmake)
  # The app initialises MPI when built with it, and OpenMPI leaks at exit
  # by design: the leak checker must not count that (as for the MPI tests).
  if(VISMO_SANITIZE AND TARGET vismo::mpi)
    set_tests_properties(synthetic_spheres_json_keys PROPERTIES
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
