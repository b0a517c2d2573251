// Runs the body of a C entry point so that no exception leaves it: each is
// turned into a vismo_status and this thread's last error message.
#pragma once

#include <string>

#include "vismo/vismo.h"

namespace vismo::detail {

/// Records `message` as this thread's last error and returns `status`.
vismo_status fail(vismo_status status, const std::string& message);

/// The status and message of the exception being handled (call inside a
/// catch block only).
vismo_status fail_with_current_exception();

/// Calls `body` (returning nothing) and returns VISMO_OK, or the status of
/// whatever it threw.
template <class Body>
vismo_status guarded_call(Body&& body) noexcept {
  try {
    body();
    return VISMO_OK;
  } catch (...) {
    return fail_with_current_exception();
  }
}

}  // namespace vismo::detail
