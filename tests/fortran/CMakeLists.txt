# The Fortran module's tests, built with the floating-point traps the codes
# it serves arm (-ffpe-trap=invalid,zero,overflow); the MPI ones (including
# the placements of test_fortran_placement) run under mpirun at 1 and 2 ranks.
if(NOT TARGET vismo_fortran)
  return()
endif()
find_package(MPI COMPONENTS Fortran)

add_library(vismo_fortran_test_checks STATIC test_checks.f90)
set_target_properties(vismo_fortran_test_checks PROPERTIES Fortran_MODULE_DIRECTORY
                                                           ${CMAKE_CURRENT_BINARY_DIR}/modules)
target_include_directories(vismo_fortran_test_checks PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/modules)
target_link_libraries(vismo_fortran_test_checks PUBLIC vismo::fortran)

# vismo_add_fortran_test(name [libraries...]): one program, with traps armed.
function(vismo_add_fortran_test name)
  add_executable(${name} ${name}.f90)
  target_link_libraries(${name} PRIVATE vismo_fortran_test_checks ${ARGN})
  target_compile_definitions(${name} PRIVATE VISMO_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
  # -cpp for VISMO_TEST_OUTPUT, whose path may take a line past 132 columns.
  target_compile_options(${name} PRIVATE -cpp -ffree-line-length-none -std=f2008 -Wall -Wextra
                                         -ffpe-trap=invalid,zero,overflow)
  if(VISMO_WARNINGS_AS_ERRORS)
    target_compile_options(${name} PRIVATE -Werror)
  endif()
endfunction()

vismo_add_fortran_test(test_fortran_errors)
add_test(NAME fortran_errors COMMAND test_fortran_errors)

if(VISMO_WITH_MPI AND MPI_Fortran_FOUND)
  set(fortran_mpi_env "OMPI_MCA_rmaps_base_oversubscribe=1")
  if(VISMO_SANITIZE)
    list(APPEND fortran_mpi_env "ASAN_OPTIONS=detect_leaks=0")
  endif()
  set(mpirun ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG})
  set(mpirun_flags --oversubscribe --allow-run-as-root ${MPIEXEC_PREFLAGS})

  vismo_add_fortran_test(test_fortran_mpi MPI::MPI_Fortran)
  vismo_add_fortran_test(test_fortran_stop MPI::MPI_Fortran)
  vismo_add_fortran_test(test_fortran_placement MPI::MPI_Fortran)
  set(mpi_tests)
  foreach(ranks 1 2)
    add_test(NAME fortran_mpi_np${ranks} COMMAND ${mpirun} ${ranks} ${mpirun_flags} $<TARGET_FILE:test_fortran_mpi>)
    add_test(NAME fortran_placement_np${ranks}
             COMMAND ${mpirun} ${ranks} ${mpirun_flags} $<TARGET_FILE:test_fortran_placement>)
    list(APPEND mpi_tests fortran_placement_np${ranks})
    set_tests_properties(fortran_placement_np${ranks} PROPERTIES PROCESSORS ${ranks})
    # A failure without ierr stops every rank with the message (and mpirun fails).
    add_test(NAME fortran_stop_config_np${ranks}
             COMMAND sh -c "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --allow-run-as-root \
$<TARGET_FILE:test_fortran_stop> config 2>&1; echo exit $?")
    add_test(NAME fortran_stop_shape_np${ranks}
             COMMAND sh -c "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --allow-run-as-root \
$<TARGET_FILE:test_fortran_stop> shape 2>&1; echo exit $?")
    list(APPEND mpi_tests fortran_mpi_np${ranks} fortran_stop_config_np${ranks} fortran_stop_shape_np${ranks})
    set_tests_properties(fortran_mpi_np${ranks} fortran_stop_config_np${ranks} fortran_stop_shape_np${ranks}
                         PROPERTIES PROCESSORS ${ranks})
  endforeach()
  # Each rank's message, then a non-zero exit and never "not stopped".
  set_tests_properties(fortran_stop_config_np1 PROPERTIES PASS_REGULAR_EXPRESSION
                       "vismo: vismo_create failed with status 2: <configuration text>:1:9: scenes.*exit [1-9]")
  set_tests_properties(fortran_stop_config_np2 PROPERTIES PASS_REGULAR_EXPRESSION
                       "vismo_create failed with status 2.*vismo_create failed with status 2.*exit [1-9]")
  set_tests_properties(fortran_stop_shape_np1 fortran_stop_shape_np2 PROPERTIES PASS_REGULAR_EXPRESSION
                       "vismo: vismo_add_field: field 'rho' has shape 6x6x6, but owned nodes 6x6x5.*exit [1-9]")
  set_tests_properties(fortran_stop_config_np1 fortran_stop_config_np2 fortran_stop_shape_np1
                       fortran_stop_shape_np2 PROPERTIES FAIL_REGULAR_EXPRESSION "not stopped")

  if(MPI_Fortran_HAVE_F08_MODULE)
    vismo_add_fortran_test(test_fortran_f08 MPI::MPI_Fortran)
    add_test(NAME fortran_f08_np2 COMMAND ${mpirun} 2 ${mpirun_flags} $<TARGET_FILE:test_fortran_f08>)
    set_tests_properties(fortran_f08_np2 PROPERTIES PROCESSORS 2)
    list(APPEND mpi_tests fortran_f08_np2)
  endif()
  set_tests_properties(${mpi_tests} PROPERTIES TIMEOUT 300 ENVIRONMENT "${fortran_mpi_env}")
  set_tests_properties(fortran_mpi_np1 fortran_mpi_np2 PROPERTIES RESOURCE_LOCK vismo_fortran_mpi)
endif()

# The demo (apps/fortran_demo), built with traps armed, at 2 and 4 ranks; its
# images of step 5 are checked against the C++ Renderer's of the fields it
# wrote at that step (check_demo_images.cpp, run_fortran_demo.cmake says
# what each comparison allows and why).
if(TARGET fortran_demo)
  add_executable(check_demo_images check_demo_images.cpp)
  target_link_libraries(check_demo_images PRIVATE vismo::insitu PkgConfig::OIIO)
  target_compile_features(check_demo_images PRIVATE cxx_std_20)
  vismo_set_warnings(check_demo_images)
  foreach(ranks 2 4)
    add_test(NAME fortran_demo_np${ranks}
             COMMAND ${CMAKE_COMMAND} -DDEMO=$<TARGET_FILE:fortran_demo> -DMPIEXEC=${MPIEXEC_EXECUTABLE}
                     -DRANKS=${ranks} -DCONFIG=${PROJECT_SOURCE_DIR}/apps/fortran_demo/fortran_demo.yaml
                     -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/demo_np${ranks}
                     -DCHECK=$<TARGET_FILE:check_demo_images>
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fortran_demo.cmake)
    set_tests_properties(fortran_demo_np${ranks} PROPERTIES PROCESSORS ${ranks} TIMEOUT 300
                         ENVIRONMENT "${fortran_mpi_env}")
  endforeach()
endif()
