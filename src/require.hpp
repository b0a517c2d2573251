// The check every entry point makes of what it was handed.
#pragma once

#include <new>
#include <string>
#include <utility>

#include "vismo/error.hpp"

namespace vismo::detail {

/// Throws InvalidArgument with `message` (which names the field, key or
/// rank at fault) unless `ok`.
inline void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

/// f(), with std::bad_alloc turned into a vismo::Error naming `call`: a host
/// catching vismo::Error must not meet another exception from vismo.
template <class F>
auto with_memory_errors_named(const char* call, F&& f) -> decltype(f()) {
  try {
    return std::forward<F>(f)();
  } catch (const std::bad_alloc&) {
    throw Error(std::string(call) + ": out of memory (the image, the blocks' tables or the ray queues)");
  }
}

}  // namespace vismo::detail
