# Renders one synthetic_spheres scene of --ownership disjoint --ghost 2
# blocks (a lattice march) twice, launched by LAUNCH (empty: one process;
# else e.g. mpirun ... -np 2), with --stepping fixed and adaptive: the leaps
# on the lattice skip only samples that flag nothing, so the images must be
# identical (COMPARE with no pixel allowed to differ), and the leaping march
# must take fewer samples. ARGS (the scene's flags) and LAUNCH are
# space-separated command lines.
separate_arguments(args UNIX_COMMAND "${ARGS}")
separate_arguments(launch UNIX_COMMAND "${LAUNCH}")
set(common --n 40 --K 2 --width 160 --height 80 --threads 1 --ownership disjoint --ghost 2 --json ${args})
file(MAKE_DIRECTORY ${OUTDIR})
foreach(stepping fixed adaptive)
  execute_process(COMMAND ${launch} ${APP} ${common} --stepping ${stepping} --out ${OUTDIR}/${stepping}.ppm
                  OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "--stepping ${stepping} render failed (${rc}): ${err}")
  endif()
  string(JSON samples_${stepping} GET "${out}" samples)
endforeach()
execute_process(COMMAND ${COMPARE} ${OUTDIR}/fixed.ppm ${OUTDIR}/adaptive.ppm 0 0
                OUTPUT_VARIABLE cmp ERROR_VARIABLE err RESULT_VARIABLE rc)
message(STATUS "${cmp}; samples fixed ${samples_fixed}, adaptive ${samples_adaptive}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the leaping lattice march's image is not fixed stepping's: ${cmp}${err}")
endif()
if(NOT samples_adaptive LESS samples_fixed)
  message(FATAL_ERROR "the leaping lattice march took ${samples_adaptive} samples, fixed stepping ${samples_fixed}")
endif()
