// The check that the fields of one block can be marched together.
#pragma once

#include "vismo/field_set.hpp"

namespace vismo::detail {

/// Throws InvalidArgument naming the field when the fields of `set` do not
/// share one grid (dims, origin, spacing), or when its spacing is outside
/// [1e-20, 1e20], where index-space marching in float would leave float's
/// normal range.
void require_common_grid(const FieldSet& set);

}  // namespace vismo::detail
