# The in-situ Renderer: configuration parsing (against docs/config.md and a
# corpus of broken files), publishing, triggers and asynchronous output.
foreach(name test_config test_renderer)
  vismo_add_gtest(${name} SOURCES ${name}.cpp LIBS vismo::insitu)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/insitu)
  target_link_libraries(${name} PRIVATE vismo::yaml-cpp)
  target_compile_definitions(${name} PRIVATE VISMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

# The examples of docs/config.md, rendered through the app.
if(TARGET synthetic_spheres)
  vismo_add_gtest(test_config_examples SOURCES test_config_examples.cpp)
  target_compile_definitions(test_config_examples PRIVATE VISMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             SYNTHETIC_SPHERES="$<TARGET_FILE:synthetic_spheres>")
  add_dependencies(test_config_examples synthetic_spheres)
endif()
