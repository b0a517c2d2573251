# The in-situ Renderer: configuration parsing (against docs/config.md and a
# corpus of broken files), publishing, triggers and asynchronous output.
foreach(name test_config test_renderer)
  vismo_add_gtest(${name} SOURCES ${name}.cpp LIBS vismo::insitu)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src/insitu)
  target_link_libraries(${name} PRIVATE vismo::yaml-cpp)
  target_compile_definitions(${name} PRIVATE VISMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
