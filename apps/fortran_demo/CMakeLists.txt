# apps/fortran_demo: a Fortran MPI simulation rendering in situ through the
# module vismo, built with the floating-point traps its kind of code arms.
# Also built by the Makefile beside it (pkg-config vismo-fortran).
find_package(MPI COMPONENTS Fortran)
if(NOT MPI_Fortran_FOUND)
  message(STATUS "fortran_demo: no MPI for Fortran, not built")
  return()
endif()
add_executable(fortran_demo halo_exchange.f90 field_dump.f90 fortran_demo.f90)
set_target_properties(fortran_demo PROPERTIES Fortran_MODULE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/modules)
target_link_libraries(fortran_demo PRIVATE vismo::fortran MPI::MPI_Fortran)
target_compile_options(fortran_demo PRIVATE -std=f2008 -Wall -Wextra -ffpe-trap=invalid,zero,overflow)
if(VISMO_WARNINGS_AS_ERRORS)
  target_compile_options(fortran_demo PRIVATE -Werror)
endif()
