// The checks of a frame, in one place: the plan makes them once.
#pragma once

#include <vector>

#include "vismo/field_set.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// Throws InvalidArgument naming the key (scene.width, options.step,
/// scene.slices[k].plane.normal, scene.volume.transfer..., options.hit_arithmetic,
/// ...) of the first value the scene cannot be drawn with, or naming the
/// field of a block whose fields do not share one grid (require_common_grid).
/// Level statistics and slice ranges must be resolved first.
void validate_frame(const Scene& scene, const std::vector<FieldSet>& blocks);

}  // namespace vismo::detail
