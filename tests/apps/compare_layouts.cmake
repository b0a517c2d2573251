# Renders one synthetic_spheres scene twice, shared faces in one process
# (the reference) and --ownership disjoint --ghost GHOST launched by LAUNCH
# (empty: one process; else e.g. mpirun ... -np 2), and compares the PPMs
# with COMPARE: coverage must be identical, at most MAX_PIXELS pixels may
# differ, by at most MAX_LEVELS/255. ARGS (the scene's flags) and LAUNCH are
# space-separated command lines.
separate_arguments(args UNIX_COMMAND "${ARGS}")
separate_arguments(launch UNIX_COMMAND "${LAUNCH}")
set(common --n 40 --K 2 --width 160 --height 80 --threads 1 ${args})
file(MAKE_DIRECTORY ${OUTDIR})
execute_process(COMMAND ${APP} ${common} --ownership shared --out ${OUTDIR}/shared.ppm
                OUTPUT_QUIET ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "shared render failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${launch} ${APP} ${common} --ownership disjoint --ghost ${GHOST} --json
                        --out ${OUTDIR}/disjoint.ppm
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "disjoint render failed (${rc}): ${err}")
endif()
string(JSON ownership GET "${out}" ownership)
string(JSON ghost GET "${out}" ghost)
string(JSON ranks GET "${out}" ranks)
string(JSON threads_used_ranks LENGTH "${out}" threads_used)
math(EXPR last "${threads_used_ranks} - 1")
string(JSON threads_used_last GET "${out}" threads_used ${last})
# Each rank ran the --threads 1 it was given, and every rank is reported.
if(NOT threads_used_ranks EQUAL ranks OR NOT threads_used_last EQUAL 1)
  message(FATAL_ERROR "--json threads_used does not list 1 thread for each of the ${ranks} ranks:\n${out}")
endif()
if(NOT ownership STREQUAL "disjoint" OR NOT ghost EQUAL GHOST)
  message(FATAL_ERROR "--json does not report the layout asked for:\n${out}")
endif()
execute_process(COMMAND ${COMPARE} ${OUTDIR}/shared.ppm ${OUTDIR}/disjoint.ppm ${MAX_PIXELS} ${MAX_LEVELS}
                OUTPUT_VARIABLE cmp ERROR_VARIABLE err RESULT_VARIABLE rc)
message(STATUS "${cmp}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "disjoint differs from shared beyond ${MAX_PIXELS} pixels / ${MAX_LEVELS} levels: ${cmp}${err}")
endif()
