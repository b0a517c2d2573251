# vismo::fortran — the Fortran module vismo (vismo.f90) over the C interface.
# The compiled module file is compiler-specific: other compilers build
# vismo.f90 themselves (it is installed too, see docs/fortran.md).
add_library(vismo_fortran vismo.f90)
add_library(vismo::fortran ALIAS vismo_fortran)
set(vismo_fortran_module_dir "${CMAKE_CURRENT_BINARY_DIR}/modules")
set_target_properties(vismo_fortran PROPERTIES EXPORT_NAME fortran VERSION ${PROJECT_VERSION}
                                               SOVERSION ${PROJECT_VERSION_MAJOR}
                                               Fortran_MODULE_DIRECTORY ${vismo_fortran_module_dir})
target_include_directories(vismo_fortran PUBLIC $<BUILD_INTERFACE:${vismo_fortran_module_dir}>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/vismo/fortran>)
target_link_libraries(vismo_fortran PUBLIC vismo::c)
target_compile_options(vismo_fortran PRIVATE -std=f2008 -Wall -Wextra)
if(VISMO_WARNINGS_AS_ERRORS)
  target_compile_options(vismo_fortran PRIVATE -Werror)
endif()

if(VISMO_INSTALL)
  # Installed as the "fortran" component: find_package(vismo COMPONENTS
  # fortran), and the pkg-config module vismo-fortran. The module file goes to
  # include/vismo/fortran, the source to share/vismo/fortran.
  install(TARGETS vismo_fortran EXPORT vismoFortranTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES "${vismo_fortran_module_dir}/vismo.mod" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vismo/fortran)
  install(FILES vismo.f90 DESTINATION ${CMAKE_INSTALL_DATADIR}/vismo/fortran)
  install(EXPORT vismoFortranTargets NAMESPACE vismo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vismo)
  set(VISMO_FORTRAN_COMPILER "${CMAKE_Fortran_COMPILER_ID} ${CMAKE_Fortran_COMPILER_VERSION}")
  configure_file(vismo-fortran.pc.in "${PROJECT_BINARY_DIR}/pkgconfig/vismo-fortran.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/pkgconfig/vismo-fortran.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
