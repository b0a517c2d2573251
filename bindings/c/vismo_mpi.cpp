// The entry points of vismo.h and vismo/mpi/vismo_mpi.h that render over an
// MPI communicator, given as a Fortran handle or as an MPI_Comm.
#include "vismo/mpi/vismo_mpi.h"

#include <string>

#include "guarded_call.hpp"
#include "renderer_handle.hpp"
#include "vismo/mpi/communicator.hpp"

namespace {

// vismo.h declares the handle as int so that it needs no mpi.h.
static_assert(sizeof(MPI_Fint) == sizeof(int), "vismo.h passes MPI_Fint as int");

std::unique_ptr<vismo::Communicator> duplicate(MPI_Comm comm, const char* call) {
  if (comm == MPI_COMM_NULL)
    throw vismo::InvalidArgument(std::string(call) + ": the communicator is MPI_COMM_NULL");
  return std::make_unique<vismo::MpiCommunicator>(comm);
}

vismo_status create(MPI_Comm comm, const vismo::ConfigSource& source, vismo_renderer** renderer,
                    const char* call) {
  return vismo::detail::guarded_call(
      [&] { vismo::detail::create_renderer(duplicate(comm, call), source, renderer); });
}

}  // namespace

using vismo::detail::required_text;

extern "C" {

vismo_status vismo_create_from_file_comm(MPI_Comm comm, const char* path, vismo_renderer** renderer) {
  if (path == nullptr)
    return vismo::detail::fail(VISMO_ERROR_INVALID_ARGUMENT, "vismo_create: the path is null");
  return create(comm, vismo::ConfigSource::file(path), renderer, "vismo_create_from_file_comm");
}

vismo_status vismo_create_from_text_comm(MPI_Comm comm, const char* yaml, vismo_renderer** renderer) {
  if (yaml == nullptr)
    return vismo::detail::fail(VISMO_ERROR_INVALID_ARGUMENT, "vismo_create: the text is null");
  return create(comm, vismo::ConfigSource::text(yaml), renderer, "vismo_create_from_text_comm");
}

vismo_status vismo_create_from_file_fortran_comm(int fortran_comm, const char* path,
                                                 vismo_renderer** renderer) {
  return vismo_create_from_file_comm(MPI_Comm_f2c(fortran_comm), path, renderer);
}

vismo_status vismo_create_from_text_fortran_comm(int fortran_comm, const char* yaml,
                                                 vismo_renderer** renderer) {
  return vismo_create_from_text_comm(MPI_Comm_f2c(fortran_comm), yaml, renderer);
}

}  // extern "C"
