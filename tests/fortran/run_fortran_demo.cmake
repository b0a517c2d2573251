# Run by the fortran_demo_np* tests (cmake -P): runs apps/fortran_demo under mpirun in a fresh folder
# for 10 steps of a 16^3 grid and checks that every image of steps 0, 5 and 10 is there and that the
# images change as the density moves; then CHECK (check_demo_images) renders the fields the demo wrote
# at step 5 through the C++ Renderer in one process and compares the images of that step.
foreach(var DEMO MPIEXEC RANKS CONFIG WORK_DIR CHECK)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_fortran_demo.cmake: -D${var}=... is required")
  endif()
endforeach()
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
execute_process(COMMAND ${MPIEXEC} -np ${RANKS} --oversubscribe --allow-run-as-root "${DEMO}" "${CONFIG}" 10 16 5
                WORKING_DIRECTORY "${WORK_DIR}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "fortran_demo at ${RANKS} ranks failed (${rc}):\n${out}\n${err}")
endif()
message(STATUS "${out}")
foreach(step 0000 0005 0010)
  foreach(image blob_orbit_0 blob_orbit_1 cloud_top cloud_side)
    set(path "${WORK_DIR}/fortran_demo_images/${image}_${step}.png")
    if(NOT EXISTS "${path}")
      message(FATAL_ERROR "fortran_demo at ${RANKS} ranks wrote no ${path}")
    endif()
  endforeach()
endforeach()
foreach(image blob_orbit_0 cloud_top)
  file(SHA256 "${WORK_DIR}/fortran_demo_images/${image}_0000.png" first)
  file(SHA256 "${WORK_DIR}/fortran_demo_images/${image}_0010.png" last)
  if(first STREQUAL last)
    message(FATAL_ERROR "fortran_demo at ${RANKS} ranks: ${image} did not change from step 0 to step 10")
  endif()
endforeach()

# check_demo_images CONFIG DEMO_DIR MODE [SCENE:MAX_PIXELS:MAX_LEVELS ...]; each run also requires the
# same pixels covered as the demo's images (a seam is a missing cell, so missing pixels).
function(check_images mode)
  execute_process(COMMAND "${CHECK}" "${CONFIG}" "${WORK_DIR}" ${mode} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${mode}:\n${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "fortran_demo at ${RANKS} ranks: its images of step 5 differ from the C++ renderer's "
                        "(${mode}, ${rc}):\n${out}\n${err}")
  endif()
endfunction()

# The same blocks (owned nodes, ghost layer, placement) in one process: the same rays over the same
# blocks, the same image. Bitwise: isosurface and slice (depth compositing is exact), and the volume
# too (its `over` compositing is exact at 2 ranks; at 4, measured bitwise as well).
check_images(blocks)

# The global grid as one periodic block, as one rank of the demo registers it (bitwise equal to
# `mpirun -np 1`). The demo's blocks keep one ghost layer; vismo fetches the second from the
# neighbouring ranks (RenderOptions::fetch_ghost_layers), so the cells between two ranks' nodes are
# shaded from the central normals one block has, and every segment of the volume is marched on the
# global lattice (docs/compositing.md). Measured: bitwise equal at 2 and 4 ranks (with the one
# ghost layer alone: 32 pixels up to 21/255 and 15 up to 27/255 on the isosurface, and 235 pixels
# by 1/255 on the volume's side view at 4 ranks). A grazing ray whose near-miss check reaches
# across a rank face can still differ (docs/compositing.md: at most a pixel or two per image in
# the tests), so each image may have 4 pixels off.
check_images(assembled "blob:4:255" "cloud:4:255")
