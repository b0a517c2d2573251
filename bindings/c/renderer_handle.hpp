// What a vismo_renderer of the C interface holds: the Renderer and, with
// MPI, the communicator it renders over (which must outlive it).
#pragma once

#include <memory>

#include "vismo/communicator.hpp"
#include "vismo/renderer.hpp"
#include "vismo/vismo.h"

struct vismo_renderer {
  // Declared first so that it is destroyed after the renderer.
  std::unique_ptr<vismo::Communicator> comm;
  std::unique_ptr<vismo::Renderer> renderer;
};

namespace vismo::detail {

/// Stores a new handle for `source` (over `comm` when not null) in *out;
/// throws InvalidArgument for a null `out`.
void create_renderer(std::unique_ptr<Communicator> comm, const ConfigSource& source, vismo_renderer** out);

/// Throws InvalidArgument naming `call` for a null handle.
vismo::Renderer& renderer_of(vismo_renderer* handle, const char* call);
const vismo::Renderer& renderer_of(const vismo_renderer* handle, const char* call);

/// Throws InvalidArgument naming `what` for a null C string.
const char* required_text(const char* text, const char* what);

}  // namespace vismo::detail
