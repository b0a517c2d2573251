# A separate project that uses the installed vismo package exactly as the README tells users to.
cmake_minimum_required(VERSION 3.21)
project(vismo_consumer LANGUAGES CXX)

find_package(vismo REQUIRED COMPONENTS insitu)
if(EXPECTED_VISMO_VERSION AND NOT vismo_VERSION VERSION_EQUAL EXPECTED_VISMO_VERSION)
  message(FATAL_ERROR "found vismo ${vismo_VERSION}, expected ${EXPECTED_VISMO_VERSION}")
endif()

add_executable(vismo_consumer main.cpp)
target_link_libraries(vismo_consumer PRIVATE vismo::vismo vismo::insitu)
# C++17: what the public headers promise (the NEC compiler's limit), not what vismo's tests use.
set_target_properties(vismo_consumer PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_compile_options(vismo_consumer PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wold-style-cast)
if(CONSUMER_WARNINGS_AS_ERRORS)
  target_compile_options(vismo_consumer PRIVATE -Werror)
endif()
