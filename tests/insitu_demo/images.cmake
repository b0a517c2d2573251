# The images apps/insitu_demo/insitu_demo.yaml makes at each publish (its
# output.name: scene_view_step), for the run_* scripts beside this file.
set(INSITU_DEMO_IMAGES surface_orbit_0 surface_orbit_1 surface_orbit_2 slices_orbit_0 slices_orbit_1 volume_top
                       volume_side)
