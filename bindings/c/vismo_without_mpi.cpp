// The communicator entry points of vismo.h in a build without MPI: they
// fail with a status that says so.
#include "guarded_call.hpp"

extern "C" {

vismo_status vismo_create_from_file_fortran_comm(int, const char*, vismo_renderer** renderer) {
  if (renderer != nullptr) *renderer = nullptr;
  return vismo::detail::fail(VISMO_ERROR_RUNTIME, "vismo was built without MPI (VISMO_WITH_MPI=OFF)");
}

vismo_status vismo_create_from_text_fortran_comm(int, const char*, vismo_renderer** renderer) {
  if (renderer != nullptr) *renderer = nullptr;
  return vismo::detail::fail(VISMO_ERROR_RUNTIME, "vismo was built without MPI (VISMO_WITH_MPI=OFF)");
}

}  // extern "C"
