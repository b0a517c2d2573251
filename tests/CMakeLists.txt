# The GoogleTest suite. Every tests/test_*.cpp is one executable whose tests
# CTest lists one by one; subfolders with a CMakeLists.txt add their own
# (backends, MPI, installation).
include(GoogleTest)

# vismo_add_gtest(name SOURCES ... [LIBS ...]): a test executable registered with CTest.
function(vismo_add_gtest name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE vismo::vismo vismo_spheres GTest::gtest GTest::gtest_main ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_features(${name} PRIVATE cxx_std_20)
  vismo_set_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

file(GLOB VISMO_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${VISMO_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  # Only the image tests read files back (through OpenImageIO); the others
  # start without it (see src/image_io_loader.cpp).
  if(name MATCHES "^test_image_io")
    vismo_add_gtest(${name} SOURCES ${source} LIBS PkgConfig::OIIO)
  else()
    vismo_add_gtest(${name} SOURCES ${source})
  endif()
endforeach()

file(GLOB VISMO_TEST_SUBDIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${VISMO_TEST_SUBDIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
