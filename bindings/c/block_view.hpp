// A vismo_block of the C interface as the FieldView the Renderer reads.
#pragma once

#include <string>

#include "vismo/field.hpp"
#include "vismo/vismo.h"

namespace vismo::detail {

/// The view of `block`'s owned nodes and of as many ghost layers as every
/// side has (FieldView's ghost width is one number for all six sides; extra
/// layers on some sides are left out of the view). Throws InvalidArgument
/// naming `field` for a null array, an unknown type, non-positive extents,
/// negative ghost widths, fewer than two owned nodes along an axis, or an
/// element count that does not match the extents.
AnyField block_view(const vismo_block& block, const std::string& field);

}  // namespace vismo::detail
