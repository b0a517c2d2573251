# A separate Fortran project that uses the installed vismo package through
# find_package(vismo COMPONENTS fortran), as docs/fortran.md tells users to.
cmake_minimum_required(VERSION 3.21)
project(vismo_fortran_consumer LANGUAGES Fortran)

find_package(vismo REQUIRED COMPONENTS fortran)
add_executable(vismo_fortran_consumer consumer.f90)
target_link_libraries(vismo_fortran_consumer PRIVATE vismo::fortran)
target_compile_options(vismo_fortran_consumer PRIVATE -std=f2008 -Wall -Wextra)
if(CONSUMER_WARNINGS_AS_ERRORS)
  target_compile_options(vismo_fortran_consumer PRIVATE -Werror)
endif()
