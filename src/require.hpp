// The check every entry point makes of what it was handed.
#pragma once

#include <string>

#include "vismo/error.hpp"

namespace vismo::detail {

/// Throws InvalidArgument with `message` (which names the field, key or
/// rank at fault) unless `ok`.
inline void require(bool ok, const std::string& message) {
  if (!ok) throw InvalidArgument(message);
}

}  // namespace vismo::detail
