// The one object of vismo_test_headers: CMake compiles the tests' precompiled
// header (tests/CMakeLists.txt) for it, and every gtest executable reuses it.
