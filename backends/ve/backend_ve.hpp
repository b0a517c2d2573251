// The VE backend's table (registered by the generated backend registry).
#pragma once

#include "backends.hpp"

namespace vismo::detail {

const BackendOps& ve_backend_ops();

}  // namespace vismo::detail
