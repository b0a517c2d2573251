// Looking up compiled backends by id and name.
#include "backends.hpp"

#include <vector>

#include "vismo/error.hpp"
#include "vismo/render.hpp"

#ifndef VISMO_DEFAULT_BACKEND
#define VISMO_DEFAULT_BACKEND scalar
#endif

namespace vismo {

namespace {

Backend configured_default() {
  const Backend wanted = Backend::VISMO_DEFAULT_BACKEND;
  for (const auto* ops : detail::compiled_backends())
    if (ops->id == wanted) return wanted;
  return Backend::scalar;
}

}  // namespace

const detail::BackendOps* detail::find_backend(Backend backend) {
  if (backend == Backend::automatic) backend = configured_default();
  for (const auto* ops : compiled_backends())
    if (ops->id == backend) return ops;
  return nullptr;
}

const char* backend_name(Backend backend) {
  switch (backend) {
    case Backend::automatic: return "auto";
    case Backend::scalar: return "scalar";
    case Backend::highway: return "highway";
    case Backend::ve: return "ve";
  }
  return "unknown";
}

Backend parse_backend(const std::string& name) {
  for (Backend b : {Backend::automatic, Backend::scalar, Backend::highway, Backend::ve})
    if (name == backend_name(b)) return b;
  throw InvalidArgument("backend: unknown name '" + name + "' (expected auto, scalar, highway or ve)");
}

std::vector<Backend> available_backends() {
  std::vector<Backend> out{configured_default()};
  for (const auto* ops : detail::compiled_backends())
    if (ops->id != out.front()) out.push_back(ops->id);
  return out;
}

}  // namespace vismo
