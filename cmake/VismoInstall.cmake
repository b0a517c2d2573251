# Installs the library, its headers and a CMake package so that consumers can
# find_package(vismo) and link vismo::vismo.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(VISMO_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/vismo")

install(TARGETS vismo EXPORT vismoTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The image writer module of a shared libvismo sits next to it (image_io_loader.cpp).
if(TARGET vismo_image_io)
  install(TARGETS vismo_image_io LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(DIRECTORY include/vismo DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(FILES "${PROJECT_BINARY_DIR}/include/vismo/version.hpp"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vismo)
install(EXPORT vismoTargets NAMESPACE vismo:: DESTINATION ${VISMO_INSTALL_CMAKEDIR})

# The package file must recreate the private dependencies of a static
# library (a shared libvismo links OpenImageIO and Highway privately).
get_target_property(vismo_library_type vismo TYPE)
if(vismo_library_type STREQUAL "STATIC_LIBRARY")
  set(VISMO_PACKAGE_IS_STATIC TRUE)
else()
  set(VISMO_PACKAGE_IS_STATIC FALSE)
endif()
if(VISMO_WITH_HIGHWAY AND VISMO_PACKAGE_IS_STATIC)
  set(VISMO_EXPORT_NEEDS_HWY TRUE)
else()
  set(VISMO_EXPORT_NEEDS_HWY FALSE)
endif()
configure_package_config_file(cmake/vismoConfig.cmake.in
  "${PROJECT_BINARY_DIR}/vismoConfig.cmake"
  INSTALL_DESTINATION ${VISMO_INSTALL_CMAKEDIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/vismoConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/vismoConfig.cmake"
              "${PROJECT_BINARY_DIR}/vismoConfigVersion.cmake"
        DESTINATION ${VISMO_INSTALL_CMAKEDIR})
