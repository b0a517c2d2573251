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

if(VISMO_INSTALL)
  # Installed as the "c" component: find_package(vismo COMPONENTS c), and for
  # Makefiles the pkg-config module vismo (vismo.pc).
  install(TARGETS vismo_c EXPORT vismoCTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES ${PROJECT_SOURCE_DIR}/include/vismo/vismo.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vismo)
  if(VISMO_WITH_MPI)
    install(FILES include/vismo/mpi/vismo_mpi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vismo/mpi)
  endif()
  install(EXPORT vismoCTargets NAMESPACE vismo:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vismo)
  # A static libvismo_c needs the libraries it links privately on the link line.
  get_target_property(vismo_c_type vismo_c TYPE)
  if(vismo_c_type STREQUAL "STATIC_LIBRARY")
    set(VISMO_PC_LIBS_PRIVATE "-lvismo_insitu -lvismo_mpi -lvismo -lyaml-cpp -lOpenImageIO -lstdc++ -lpthread")
  else()
    set(VISMO_PC_LIBS_PRIVATE "")
  endif()
  file(RELATIVE_PATH VISMO_PC_PREFIX_FROM_PCFILEDIR "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" VISMO_PC_PREFIX_FROM_PCFILEDIR "${VISMO_PC_PREFIX_FROM_PCFILEDIR}")
  set(VISMO_PC_PREFIX_FROM_PCFILEDIR "${VISMO_PC_PREFIX_FROM_PCFILEDIR}" PARENT_SCOPE)
  configure_file(vismo.pc.in "${PROJECT_BINARY_DIR}/pkgconfig/vismo.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/pkgconfig/vismo.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endif()
