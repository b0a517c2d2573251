// For vismo::Renderer (internal, never installed): the checks of a frame
// that need no blocks, so that a configuration's scenes are checked when the
// file is read, not at the first publish.
#pragma once

#include "vismo/scene.hpp"

namespace vismo::detail {

/// Throws InvalidArgument naming the key (options.step,
/// scene.isosurfaces[k].level, scene.volume.transfer..., ...) of the first
/// setting of `scene` that no frame can be drawn with, whatever the blocks.
/// The camera is not looked at; level statistics and slice ranges not yet
/// resolved are skipped.
void validate_scene_settings(const Scene& scene);

}  // namespace vismo::detail
