# public_headers: every public header compiles on its own, as C++17 (and the
# C ones as C99), with only the public include folders on the path, and
# includes no header outside the public list (cmake/VismoPublicHeaders.cmake).
include(VismoPublicHeaders)
set(headers ${VISMO_PUBLIC_HEADERS})
set(roots ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
set(mpi_headers "")
set(mpi_include_dirs "")
if(TARGET vismo::c)
  list(APPEND headers ${VISMO_PUBLIC_HEADERS_C})
endif()
if(TARGET vismo::mpi)
  set(mpi_headers ${VISMO_PUBLIC_HEADERS_MPI})
  list(APPEND roots ${PROJECT_SOURCE_DIR}/src/mpi/include)
  if(TARGET vismo::c)
    list(APPEND mpi_headers ${VISMO_PUBLIC_HEADERS_C_MPI})
    list(APPEND roots ${PROJECT_SOURCE_DIR}/bindings/c/include)
  endif()
  set(mpi_include_dirs ${MPI_CXX_INCLUDE_DIRS} ${MPI_C_INCLUDE_DIRS})
endif()
list(APPEND headers ${mpi_headers})
set(all_headers ${VISMO_PUBLIC_HEADERS} ${VISMO_PUBLIC_HEADERS_C} ${VISMO_PUBLIC_HEADERS_MPI}
    ${VISMO_PUBLIC_HEADERS_C_MPI})
string(REPLACE ";" "," headers "${headers}")
string(REPLACE ";" "," all_headers "${all_headers}")
string(REPLACE ";" "," mpi_headers "${mpi_headers}")
string(REPLACE ";" "," roots "${roots}")
string(REPLACE ";" "," mpi_include_dirs "${mpi_include_dirs}")
add_test(NAME public_headers
         COMMAND ${CMAKE_COMMAND}
                 "-DHEADERS=${headers}" "-DALL_HEADERS=${all_headers}" "-DMPI_HEADERS=${mpi_headers}"
                 "-DPUBLIC_ROOTS=${roots}" "-DMPI_INCLUDE_DIRS=${mpi_include_dirs}"
                 "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DC_COMPILER=${CMAKE_C_COMPILER}"
                 "-DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/compiled"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_public_headers.cmake)
# Compiles every header on its own: among the longest tests, started early (COST, as install_consumer).
set_tests_properties(public_headers PROPERTIES TIMEOUT 600 COST 100)
