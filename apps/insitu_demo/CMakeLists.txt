# apps/insitu_demo: a C++ MPI simulation (a tracer advected by a periodic
# Taylor-Green vortex, 3-D blocks with one ghost layer) rendering in situ
# through vismo::Renderer as insitu_demo.yaml configures it.
add_executable(insitu_demo main.cpp options.cpp block_decomposition.cpp halo_exchange.cpp advection.cpp
                           config_source.cpp step_log.cpp)
target_link_libraries(insitu_demo PRIVATE vismo::insitu vismo::mpi yaml-cpp)
target_compile_features(insitu_demo PRIVATE cxx_std_20)
target_compile_definitions(insitu_demo PRIVATE
                           INSITU_DEMO_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/insitu_demo.yaml")
vismo_set_warnings(insitu_demo)
