# The synthetic_spheres flags and --json keys are a contract that other
# tools read: a small render through the app must print one JSON object
# holding every key, with the counts that must add up.
if(TARGET synthetic_spheres)
  add_test(NAME synthetic_spheres_json_keys
           COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:synthetic_spheres>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_json_keys.cmake)
  # --ownership disjoint renders what the shared layout renders: the same
  # nodes, the same blocks' boxes. Its blocks have a placement, so their
  # isosurfaces march the global lattice (docs/compositing.md) where the
  # shared layout's march in each block's own frame: float hits move by
  # rounding (iso_g*: measured 21 pixels of 5,686, up to 22/255, coverage
  # equal, at ghost 1 and 2, in one process and at 2 ranks alike). Volumes
  # march the global lattice too, integrating the step that straddles the
  # rank face whole where the shared layout integrates it as two pieces, one
  # per block (measured 532 of 8,603 covered pixels, up to 1/255, coverage
  # equal, at ghost 1 and 2, in one process and at 2 ranks alike), at a
  # fixed step of 0.75 voxels: the automatic step is at most a voxel on
  # disjoint blocks and may be longer on shared ones. Bitwise
  # for hits solved in double, for slices, and for the unshaded
  # surfaces cut by the face (--s 1.5 --normals none). Shaded,
  # the cut surface's normals differ in the pixel columns straddling the
  # face: there the field has a crease (each lattice cell's own sphere), the
  # shared layout takes one-sided differences and disjoint ghosts central
  # ones. The front view's face is 4 columns of 80 rows wide (320 pixels);
  # measured 212 at ghost 2 and at ghost 1 (whose second layer is fetched),
  # up to 77/255, coverage equal.
  add_executable(compare_ppm compare_ppm.cpp)
  target_compile_features(compare_ppm PRIVATE cxx_std_20)
  vismo_set_warnings(compare_ppm)
  set(launches one)
  if(TARGET vismo::mpi AND MPIEXEC_EXECUTABLE)
    list(APPEND launches mpi2)
  endif()
  set(layout_cases
      "iso_g1|1|32|24|--view oblique"
      "iso_g2|2|32|24|--view oblique"
      "iso_double_g2|2|0|0|--view oblique --arithmetic double"
      "cut_unshaded_g2|2|0|0|--s 1.5 --view front --normals none --arithmetic double"
      "cut_unshaded_g1|1|0|0|--s 1.5 --view front --normals none"
      "cut_shaded_g2|2|320|78|--s 1.5 --view front"
      "volume_g1|1|640|1|--s 1.5 --view oblique --volume --volume-step 0.75"
      "volume_g2|2|640|1|--s 1.5 --view oblique --volume --volume-step 0.75"
      "slice_g1|1|0|0|--s 1.5 --view oblique --slice z=0.5")
  foreach(launch IN LISTS launches)
    set(launcher "")
    if(launch STREQUAL "mpi2")
      set(launcher "${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 --oversubscribe --allow-run-as-root")
    endif()
    foreach(c IN LISTS layout_cases)
      string(REPLACE "|" ";" f "${c}")
      list(GET f 0 name)
      list(GET f 1 ghost)
      list(GET f 2 max_pixels)
      list(GET f 3 max_levels)
      list(GET f 4 args)
      set(test synthetic_spheres_layouts_${launch}_${name})
      add_test(NAME ${test}
               COMMAND ${CMAKE_COMMAND} -DAPP=$<TARGET_FILE:synthetic_spheres> -DCOMPARE=$<TARGET_FILE:compare_ppm>
                       "-DLAUNCH=${launcher}" "-DARGS=${args}" -DGHOST=${ghost} -DMAX_PIXELS=${max_pixels}
                       -DMAX_LEVELS=${max_levels} -DOUTDIR=${CMAKE_CURRENT_BINARY_DIR}/${test}
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/compare_layouts.cmake)
      if(launch STREQUAL "mpi2")
        set_tests_properties(${test} PROPERTIES PROCESSORS 2)
      endif()
      # As below: the app initialises MPI, whose leaks at exit are by design.
      if(VISMO_SANITIZE AND TARGET vismo::mpi)
        set_tests_properties(${test} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
      endif()
    endforeach()
  endforeach()
  # The app initialises MPI when built with it, and OpenMPI leaks at exit
  # by design: the leak checker must not count that (as for the MPI tests).
  if(VISMO_SANITIZE AND TARGET vismo::mpi)
    set_tests_properties(synthetic_spheres_json_keys PROPERTIES
                         ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
endif()
