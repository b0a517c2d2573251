# vismo::c — the C interface (include/vismo/vismo.h) over the in-situ
# Renderer; with MPI also the MPI_Comm entry points (vismo/mpi/vismo_mpi.h).
add_library(vismo_c block_view.cpp guarded_call.cpp vismo_c.cpp)
add_library(vismo::c ALIAS vismo_c)
set_target_properties(vismo_c PROPERTIES EXPORT_NAME c OUTPUT_NAME vismo_c VERSION ${PROJECT_VERSION}
                                         SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(vismo_c PRIVATE cxx_std_17)
target_include_directories(vismo_c PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                          $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                   PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vismo_c PUBLIC vismo::vismo PRIVATE vismo::insitu)
if(VISMO_WITH_MPI)
  target_sources(vismo_c PRIVATE vismo_mpi.cpp)
  target_link_libraries(vismo_c PRIVATE vismo::mpi MPI::MPI_C)
else()
  target_sources(vismo_c PRIVATE vismo_without_mpi.cpp)
endif()
vismo_set_warnings(vismo_c)
