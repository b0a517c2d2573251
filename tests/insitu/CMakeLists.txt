# The in-situ Renderer: configuration parsing (against docs/config.md and a
# corpus of broken files), publishing, triggers and asynchronous output.
if(NOT TARGET vismo::insitu)
  return()
endif()
foreach(name test_config test_renderer)
  vismo_add_gtest(${name} SOURCES ${name}.cpp LIBS vismo::insitu)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/insitu)
  target_link_libraries(${name} PRIVATE yaml-cpp)
  target_compile_definitions(${name} PRIVATE VISMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The examples of docs/config.md, rendered through the app.
if(TARGET synthetic_spheres)
  vismo_add_gtest(test_config_examples SOURCES test_config_examples.cpp)
  target_compile_definitions(test_config_examples PRIVATE VISMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             SYNTHETIC_SPHERES="$<TARGET_FILE:synthetic_spheres>")
  add_dependencies(test_config_examples synthetic_spheres)
endif()

# The Renderer across ranks, at 2 and 3 ranks (one CTest case each).
if(VISMO_WITH_MPI)
  add_executable(test_renderer_mpi test_renderer_mpi.cpp)
  target_link_libraries(test_renderer_mpi PRIVATE vismo::insitu vismo::mpi vismo_spheres GTest::gtest)
  target_include_directories(test_renderer_mpi PRIVATE ${PROJECT_SOURCE_DIR}/tests/mpi ${PROJECT_SOURCE_DIR}/tests)
  target_compile_features(test_renderer_mpi PRIVATE cxx_std_20)
  vismo_set_warnings(test_renderer_mpi)
  set(VISMO_RENDERER_MPI_ENV "OMPI_MCA_rmaps_base_oversubscribe=1")
  if(VISMO_SANITIZE)
    list(APPEND VISMO_RENDERER_MPI_ENV "ASAN_OPTIONS=detect_leaks=0")
  endif()
  foreach(ranks 2 3)
    add_test(NAME renderer_mpi_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --allow-run-as-root
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_renderer_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(renderer_mpi_np${ranks} PROPERTIES PROCESSORS ${ranks} TIMEOUT 300
                         ENVIRONMENT "${VISMO_RENDERER_MPI_ENV}")
  endforeach()
endif()
