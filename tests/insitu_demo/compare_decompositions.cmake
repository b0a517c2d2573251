# Run by insitu_demo_decompositions_agree (cmake -P): the images of steps 0 and 10 that
# apps/insitu_demo made at 2 ranks (2x1x1 blocks, FIRST) and at 4 (2x2x1, SECOND). The simulation's
# values are bitwise the same under both (each node's update reads only its neighbours, the ghosts
# are exact copies, the velocities come from global indices), so every difference is the renderer's
# handling of the block faces, bounded by what docs/compositing.md ("Decompositions") states for
# disjoint ownership with one ghost layer:
# - slices: bitwise equal. An opaque slice samples one point per pixel from the same nodes with the
#   same weights wherever the block faces run.
# - volume: within 1/255 in at most 2% of the covered pixels, coverage the same. The blocks have a
#   placement and march the global lattice segment by segment, each segment integrated whole by one
#   block (docs/compositing.md, "The lattice march"): what is left is the "over" blend of the
#   blocks' layers, which a third and fourth rank reassociate. Measured with insitu_demo.yaml's
#   transfer function: 74 of 8,688 covered pixels (0.85%) at 1/255, no coverage change; stale
#   ghosts or a missing gap cell give 10-189/255 (and fail the slices and the isosurface too).
# - isosurface: the blocks march the global lattice, and the second ghost layer that the demo's
#   blocks lack is fetched from the neighbouring ranks (RenderOptions::fetch_ghost_layers), so the
#   gap cells' normals are the central ones of one block. What is left are grazing rays whose
#   near-miss check reaches across a face (docs/compositing.md: a pixel or two per image in its
#   tests), a whole hit each: measured on this grid 2 of 6,681 covered pixels (up to 39/255) and 1
#   in coverage. The bound is 1% of the covered pixels, 0.5% covered in only one image (with the
#   one ghost layer alone: up to 16% and 0.7%). A seam (a missing or doubled cell, or stale ghosts)
#   changes coverage along whole block faces.
foreach(var COMPARE FIRST SECOND)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "compare_decompositions.cmake: -D${var}=... is required")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/images.cmake)
set(failed "")
foreach(kind slices volume surface)
  if(kind STREQUAL "slices")
    set(bounds 0 0 0)
  elseif(kind STREQUAL "volume")
    set(bounds 0.02 1 0)
  else()
    set(bounds 0.01 255 0.005)
  endif()
  set(pairs "")
  foreach(image IN LISTS INSITU_DEMO_IMAGES)
    if(image MATCHES "^${kind}_")
      foreach(step 0000 0010)
        list(APPEND pairs "${FIRST}/${image}_${step}.png" "${SECOND}/${image}_${step}.png")
      endforeach()
    endif()
  endforeach()
  execute_process(COMMAND "${COMPARE}" agree ${bounds} ${pairs} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    list(APPEND failed "${kind} (bounds ${bounds})")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "the 2-rank and 4-rank images disagree beyond the stated bounds: ${failed}")
endif()
