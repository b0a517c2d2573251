// A vismo_block of the C interface as the FieldView the Renderer reads.
#pragma once

#include <string>

#include "vismo/field.hpp"
#include "vismo/vismo.h"

namespace vismo::detail {

/// The view of `block`: its owned nodes and every ghost layer, each side at
/// its own width, placed in the global grid by `placement` when it is not
/// null. Throws InvalidArgument naming `field` for a null array, an unknown
/// type, non-positive extents, negative ghost widths, fewer than two owned
/// nodes along an axis, an element count that does not match the extents,
/// or a placement that is not valid for the block (unknown ownership, a
/// periodic flag other than 0 or 1, owned nodes outside the global grid, a
/// disjoint block without the high ghost layer its gap cell needs).
AnyField block_view(const vismo_block& block, const vismo_block_placement* placement, const std::string& field);

}  // namespace vismo::detail
