# The C interface's tests: plain C99 programs that return non-zero on a
# failure. The scene and placement tests run with the floating-point traps
# (invalid, divide by zero, overflow) armed around every vismo call: traps
# change no result, so that run checks the images too.
if(NOT TARGET vismo::c)
  return()
endif()
function(vismo_add_c_test name)
  add_executable(${name} ${name}.c)
  set_target_properties(${name} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_link_libraries(${name} PRIVATE vismo::c m ${ARGN})
  target_compile_definitions(${name} PRIVATE VISMO_C_TEST_OUTPUT="${CMAKE_CURRENT_BINARY_DIR}/output")
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes)
  if(VISMO_WARNINGS_AS_ERRORS)
    target_compile_options(${name} PRIVATE -Werror)
  endif()
endfunction()

vismo_add_c_test(test_c_api_errors Threads::Threads)
# vismo.h as C++, with only its own include folder (no other vismo header).
add_library(vismo_h_as_cxx OBJECT vismo_h_as_cxx.cpp)
target_include_directories(vismo_h_as_cxx PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_features(vismo_h_as_cxx PRIVATE cxx_std_17)
vismo_set_warnings(vismo_h_as_cxx)
add_dependencies(test_c_api_errors vismo_h_as_cxx)
add_test(NAME c_api_errors COMMAND test_c_api_errors)

vismo_add_c_test(test_c_api_scenes)
add_test(NAME c_api_scenes_trapped COMMAND test_c_api_scenes --traps)

# Placed blocks (vismo_add_field_placed) draw what one block of the whole
# grid draws, with traps armed.
vismo_add_c_test(test_c_api_placement)
add_test(NAME c_api_placement_trapped COMMAND test_c_api_placement --traps)

if(VISMO_WITH_MPI)
  # OpenMPI leaks at exit by design; the sanitizers must not count that.
  set(c_mpi_test_env "OMPI_MCA_rmaps_base_oversubscribe=1")
  if(VISMO_SANITIZE)
    list(APPEND c_mpi_test_env "ASAN_OPTIONS=detect_leaks=0")
  endif()
  vismo_add_c_test(test_c_api_mpi MPI::MPI_C)
  foreach(ranks 1 2)
    add_test(NAME c_api_mpi_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --allow-run-as-root
                     ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_c_api_mpi> ${MPIEXEC_POSTFLAGS})
    set_tests_properties(c_api_mpi_np${ranks} PROPERTIES PROCESSORS ${ranks} TIMEOUT 300
                         ENVIRONMENT "${c_mpi_test_env}" RESOURCE_LOCK vismo_c_api_mpi)
  endforeach()
endif()
