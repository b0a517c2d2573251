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
