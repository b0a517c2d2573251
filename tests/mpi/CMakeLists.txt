# Distributed rendering tests. test_composite_units needs no MPI (sparse
# images, operators, moments, every strategy on threads); test_mpi_render
# runs under mpirun at 1, 2, 3, 4, 5 and 8 ranks, one CTest case each, with traps armed.
vismo_add_gtest(test_composite_units SOURCES test_composite_units.cpp TRAP_FP)

if(VISMO_WITH_MPI)
  add_executable(test_mpi_render test_mpi_render.cpp $<TARGET_OBJECTS:vismo_fp_trap_environment>)
  target_link_libraries(test_mpi_render PRIVATE vismo::vismo vismo_internal_headers vismo::mpi GTest::gtest)
  target_compile_features(test_mpi_render PRIVATE cxx_std_20)
  vismo_set_warnings(test_mpi_render)

  # OpenMPI leaks at exit by design; the sanitizers must not count that.
  set(VISMO_MPI_TEST_ENV "OMPI_MCA_rmaps_base_oversubscribe=1")
  if(VISMO_SANITIZE)
    list(APPEND VISMO_MPI_TEST_ENV "ASAN_OPTIONS=detect_leaks=0")
  endif()
  # Every rank with floating-point traps armed (fp_trap_environment.cpp): no result changes, and
  # no vismo call on any rank may raise one. Rank counts whose compositing differs: one rank, a
  # pair, odd counts, powers of two and more ranks than cores.
  foreach(ranks 1 2 3 4 5 8)
    add_test(NAME mpi_render_np${ranks}
             COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} ${ranks} --oversubscribe --allow-run-as-root
                     -x VISMO_TRAP_FP=1 ${MPIEXEC_PREFLAGS} $<TARGET_FILE:test_mpi_render> ${MPIEXEC_POSTFLAGS})
    # PROCESSORS keeps ctest -j from starting more ranks than cores at once.
    set_tests_properties(mpi_render_np${ranks} PROPERTIES PROCESSORS ${ranks} TIMEOUT 300
                         ENVIRONMENT "${VISMO_MPI_TEST_ENV};VISMO_TRAP_FP=1")
  endforeach()
endif()
