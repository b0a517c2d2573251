// Stage 5 of a frame, compositing: blocks were blended front to back as
// their rays finished; what remains is the ranks' layers (the distributed
// renderer) and the background behind everything.
#pragma once

#include "vismo/composite.hpp"
#include "vismo/image.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// The operator that composites the ranks' layers of the resolved `scene`:
/// `mode`'s, and for automatic "over" when anything is translucent (a
/// volume, a surface or slice below opacity 1), which needs the ranks in
/// visibility order, else depth.
CompositeOperator composite_operator(const Scene& scene, CompositeMode mode);

/// flatten_onto_background with the scene's background and threads;
/// returns the seconds it took.
double composite_background(Image& image, const Scene& scene);

}  // namespace vismo::detail
