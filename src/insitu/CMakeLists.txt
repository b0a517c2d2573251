# vismo::insitu — the in-situ Renderer (include/vismo/renderer.hpp): YAML
# configuration, views, triggers, output queue. The only target that uses
# yaml-cpp, privately: consumers of the shared library never see it.
add_library(vismo_insitu
  cinema_database.cpp
  config_error.cpp
  config_file.cpp
  config_parse.cpp
  config_schema.cpp
  config_validation.cpp
  field_registry.cpp
  file_name_template.cpp
  output_queue.cpp
  renderer.cpp
  shared_statistics.cpp
  triggers.cpp
  views.cpp
  yaml_document.cpp)
add_library(vismo::insitu ALIAS vismo_insitu)
set_target_properties(vismo_insitu PROPERTIES EXPORT_NAME insitu VERSION ${PROJECT_VERSION}
                                              SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(vismo_insitu PUBLIC cxx_std_17)
target_include_directories(vismo_insitu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/include)
target_link_libraries(vismo_insitu PUBLIC vismo::vismo PRIVATE yaml-cpp Threads::Threads)
vismo_set_warnings(vismo_insitu)

# Installed as the "insitu" component: find_package(vismo COMPONENTS insitu).
# yaml-cpp is private to the shared library; a static one needs it found.
if(VISMO_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS vismo_insitu EXPORT vismoInsituTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(EXPORT vismoInsituTargets NAMESPACE vismo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vismo)
endif()
