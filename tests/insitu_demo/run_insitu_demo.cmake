# Run by the insitu_demo_np* tests (cmake -P): runs apps/insitu_demo under mpirun for steps 0..10 of
# a 20^3 grid into a fresh folder, then checks that it printed a line per step and a summary, that
# every image of steps 0 and 10 is there and shows something, and that every image changed from
# step 0 to step 10 as the tracer moved.
foreach(var DEMO COMPARE MPIEXEC RANKS CONFIG WORK_DIR)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_insitu_demo.cmake: -D${var}=... is required")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/images.cmake)
separate_arguments(extra UNIX_COMMAND "${EXTRA}")
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND ${MPIEXEC} -np ${RANKS} --oversubscribe --allow-run-as-root "${DEMO}" --config "${CONFIG}"
                        --nodes 20 --steps 10 --output "${WORK_DIR}/images" ${extra}
                WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "insitu_demo at ${RANKS} ranks failed (${rc}):\n${err}")
endif()
string(REGEX MATCHALL "step +[0-9]+  t [^\n]* simulation [^\n]* vismo [^\n]* ms" step_lines "${out}")
list(LENGTH step_lines printed)
if(NOT printed EQUAL 11 OR NOT out MATCHES "vismo: 2 publishes, 14 images")
  message(FATAL_ERROR "insitu_demo at ${RANKS} ranks printed ${printed} step lines (11 expected) or no summary "
                      "of 2 publishes and 14 images")
endif()

function(check_images)
  execute_process(COMMAND "${COMPARE}" ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "insitu_demo at ${RANKS} ranks: compare_png ${ARGV0} failed")
  endif()
endfunction()

set(images "")
set(pairs "")
foreach(image IN LISTS INSITU_DEMO_IMAGES)
  set(first "${WORK_DIR}/images/${image}_0000.png")
  set(last "${WORK_DIR}/images/${image}_0010.png")
  foreach(path "${first}" "${last}")
    if(NOT EXISTS "${path}")
      message(FATAL_ERROR "insitu_demo at ${RANKS} ranks wrote no ${path}")
    endif()
  endforeach()
  list(APPEND images "${first}" "${last}")
  list(APPEND pairs "${first}" "${last}")
endforeach()
# At least 3% of the pixels off the background, in at least 50 colours.
check_images(content 0.03 50 ${images})
# The tracer moves about one node per step: after 10 steps at least a tenth
# of the covered pixels show something else.
check_images(changed 0.1 ${pairs})
