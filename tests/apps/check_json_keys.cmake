# Runs synthetic_spheres (APP) on a small scene with --json --accuracy and
# checks the object it prints: every key of the contract present, and the
# counters consistent with each other.
execute_process(COMMAND ${APP} --n 40 --K 2 --width 128 --height 64 --threads 1 --png-level 0 --accuracy --json
                OUTPUT_VARIABLE out ERROR_VARIABLE err RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "synthetic_spheres failed (${rc}): ${err}")
endif()

set(keys total_s avg_live_lanes batch_size backend simd_target threads threads_used ranks width height P n K s
    spheres view step stepping hit_correction refine block_size arithmetic blocks pixels rays_queued
    batch_steps samples hits walk_queries walk_vector_steps walk_lane_steps repeat data_generation_s
    out png_level composite scene slice_pixels jitter ownership ghost volume_step volume_integration march_step
    fetch_ghosts ghost_nodes_fetched)
foreach(key IN LISTS keys)
  string(JSON value ERROR_VARIABLE missing GET "${out}" ${key})
  if(missing)
    message(FATAL_ERROR "--json has no key '${key}': ${missing}\n${out}")
  endif()
  set(json_${key} "${value}")
endforeach()
foreach(key block_survey ray_queue ray_casting compaction compositing output slices volume_gradient ghost_layers)
  string(JSON value ERROR_VARIABLE missing GET "${out}" stages_s ${key})
  if(missing)
    message(FATAL_ERROR "--json has no key 'stages_s.${key}': ${missing}")
  endif()
endforeach()
foreach(key true_hit_pixels mismatched_pixels missed_pixels coverage_mismatch depth_rms_h depth_p99_h
            depth_max_h normal_rms_deg normal_p99_deg normal_max_deg psnr_db)
  string(JSON value ERROR_VARIABLE missing GET "${out}" accuracy ${key})
  if(missing)
    message(FATAL_ERROR "--json --accuracy has no key 'accuracy.${key}': ${missing}")
  endif()
endforeach()

# The values of the flags given, and counts that add up: every queued ray
# had its first run searched for, and a walk step has at least one live lane.
if(NOT json_width EQUAL 128 OR NOT json_height EQUAL 64 OR NOT json_n EQUAL 40 OR NOT json_K EQUAL 2
   OR NOT json_spheres EQUAL 16 OR NOT json_pixels EQUAL 8192 OR NOT json_png_level EQUAL 0
   OR NOT json_ownership STREQUAL "shared" OR NOT json_ghost EQUAL 0 OR NOT json_fetch_ghosts STREQUAL "ON"
   OR NOT json_ghost_nodes_fetched EQUAL 0)
  message(FATAL_ERROR "--json does not report the scene asked for:\n${out}")
endif()
# --threads 1 in one process: one rank, one worker thread.
string(JSON threads_used_ranks LENGTH "${out}" threads_used)
string(JSON threads_used_0 GET "${out}" threads_used 0)
if(NOT threads_used_ranks EQUAL 1 OR NOT threads_used_0 EQUAL 1)
  message(FATAL_ERROR "--json threads_used is not [1] for --threads 1 in one process:\n${out}")
endif()
if(json_rays_queued LESS 1 OR json_hits LESS 1 OR json_walk_queries LESS json_rays_queued
   OR json_walk_lane_steps LESS json_walk_vector_steps)
  message(FATAL_ERROR "--json counters do not add up:\n${out}")
endif()
