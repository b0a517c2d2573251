# The synthetic_spheres flags and --json keys are a contract that other
# tools read: a small render through the app must print one JSON object
# holding every key, with the counts that must add up.
if(TARGET synthetic_spheres)
  add_test(NAME synthetic_spheres_json_keys
           COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:synthetic_spheres>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_keys.cmake)
endif()
