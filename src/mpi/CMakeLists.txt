# vismo::mpi — the MPI transport (vismo::MpiCommunicator, vismo::MpiSession).
# A separate library so that users without MPI never need it; installed as
# the "mpi" component: find_package(vismo COMPONENTS mpi).
add_library(vismo_mpi ${VISMO_LIBRARY_TYPE} mpi_communicator.cpp)
add_library(vismo::mpi ALIAS vismo_mpi)
set_target_properties(vismo_mpi PROPERTIES EXPORT_NAME mpi VERSION ${PROJECT_VERSION}
                                           SOVERSION ${PROJECT_VERSION_MAJOR} POSITION_INDEPENDENT_CODE ON)
target_compile_features(vismo_mpi PUBLIC cxx_std_17)
target_include_directories(vismo_mpi PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(vismo_mpi PUBLIC vismo::vismo MPI::MPI_CXX)
vismo_set_warnings(vismo_mpi)

if(VISMO_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS vismo_mpi EXPORT vismoMpiTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/vismo/mpi DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vismo FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT vismoMpiTargets NAMESPACE vismo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vismo)
endif()
