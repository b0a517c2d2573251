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

// A renderer over `comm` from a file (`is_file`) or text named by `value`.
vismo_status create(MPI_Comm comm, const char* value, bool is_file, vismo_renderer** renderer,
                    const char* call) {
  return vismo::detail::guarded_call([&] {
    const std::string what = std::string(call) + (is_file ? ": the path" : ": the text");
    const char* text = vismo::detail::required_text(value, what.c_str());
    const vismo::ConfigSource source =
        is_file ? vismo::ConfigSource::file(text) : vismo::ConfigSource::text(text);
    vismo::detail::create_renderer(duplicate(comm, call), source, renderer);
  });
}

// MPI_Comm_f2c needs MPI between MPI_Init and MPI_Finalize.
bool mpi_is_running() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized != 0 && finalized == 0;
}

vismo_status not_running(const char* call, vismo_renderer** renderer) {
  if (renderer != nullptr) *renderer = nullptr;
  return vismo::detail::fail(VISMO_ERROR_RUNTIME,
                             std::string(call) + ": MPI is not initialised (or already finalised)");
}

}  // namespace

extern "C" {

vismo_status vismo_create_from_file_comm(MPI_Comm comm, const char* path, vismo_renderer** renderer) {
  return create(comm, path, true, renderer, "vismo_create_from_file_comm");
}

vismo_status vismo_create_from_text_comm(MPI_Comm comm, const char* yaml, vismo_renderer** renderer) {
  return create(comm, yaml, false, renderer, "vismo_create_from_text_comm");
}

vismo_status vismo_create_from_file_fortran_comm(int fortran_comm, const char* path,
                                                 vismo_renderer** renderer) {
  if (!mpi_is_running()) return not_running("vismo_create_from_file_fortran_comm", renderer);
  return vismo_create_from_file_comm(MPI_Comm_f2c(fortran_comm), path, renderer);
}

vismo_status vismo_create_from_text_fortran_comm(int fortran_comm, const char* yaml,
                                                 vismo_renderer** renderer) {
  if (!mpi_is_running()) return not_running("vismo_create_from_text_fortran_comm", renderer);
  return vismo_create_from_text_comm(MPI_Comm_f2c(fortran_comm), yaml, renderer);
}

}  // extern "C"
