# Google Benchmark programs: every benchmarks/bench_*.cpp is one executable.
file(GLOB VISMO_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(source ${VISMO_BENCH_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE vismo::vismo vismo_spheres benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${name} PRIVATE cxx_std_20)
  vismo_set_warnings(${name})
endforeach()

# One in-situ step against standalone render calls of the same images
# (docs/performance.md, "In-situ publish against standalone renders").
if(TARGET vismo::insitu)
  add_executable(publish_against_render publish_against_render.cpp)
  target_link_libraries(publish_against_render PRIVATE vismo::insitu vismo_spheres)
  target_include_directories(publish_against_render PRIVATE ${PROJECT_SOURCE_DIR}/src/insitu)
  target_compile_features(publish_against_render PRIVATE cxx_std_20)
  vismo_set_warnings(publish_against_render)
endif()
