# apps/insitu_demo under mpirun at 2 and 4 ranks (2x1x1 and 2x2x1 blocks),
# the 4-rank run with floating-point traps armed; then the two runs' images
# of the same steps compared (compare_decompositions.cmake says what must
# agree and why).
if(NOT TARGET insitu_demo)
  return()
endif()
add_executable(compare_png compare_png.cpp)
target_link_libraries(compare_png PRIVATE PkgConfig::OIIO)
target_compile_features(compare_png PRIVATE cxx_std_20)
vismo_set_warnings(compare_png)

set(demo_env "OMPI_MCA_rmaps_base_oversubscribe=1")
if(VISMO_SANITIZE)
  # OpenMPI leaks at exit by design (as for the other MPI tests).
  list(APPEND demo_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
endif()
foreach(ranks 2 4)
  set(extra "")
  if(ranks EQUAL 4)
    set(extra "--trap-fp")
  endif()
  add_test(NAME insitu_demo_np${ranks}
           COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:insitu_demo> -DCOMPARE=$<TARGET_FILE:compare_png>
                   -DMPIEXEC=${MPIEXEC_EXECUTABLE} -DRANKS=${ranks} "-DEXTRA=${extra}"
                   -DCONFIG=${PROJECT_SOURCE_DIR}/apps/insitu_demo/insitu_demo.yaml
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/np${ranks}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/run_insitu_demo.cmake)
  set_tests_properties(insitu_demo_np${ranks} PROPERTIES PROCESSORS ${ranks} TIMEOUT 300
                       ENVIRONMENT "${demo_env}" FIXTURES_SETUP insitu_demo_np${ranks}_images)
endforeach()
add_test(NAME insitu_demo_decompositions_agree
         COMMAND ${CMAKE_COMMAND} -DCOMPARE=$<TARGET_FILE:compare_png> -DFIRST=${CMAKE_CURRENT_BINARY_DIR}/np2/images
                 -DSECOND=${CMAKE_CURRENT_BINARY_DIR}/np4/images
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_decompositions.cmake)
set_tests_properties(insitu_demo_decompositions_agree PROPERTIES
                     FIXTURES_REQUIRED "insitu_demo_np2_images;insitu_demo_np4_images")
