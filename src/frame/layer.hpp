// This process's layer of a frame, stage after stage: plan, opaque slices,
// survey, ray queue and ray casting, slices blended under.
#pragma once

#include <vector>

#include "slice_pass.hpp"
#include "vismo/field_set.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

class SurveyCache;

/// render_local() with the slices' domain given (nullptr: these blocks);
/// render_distributed passes every rank's boxes, and a scene it resolved
/// over every rank. `surveys` (may be null): the block surveys of the
/// publish this frame belongs to.
RenderResult render_layer(const std::vector<FieldSet>& blocks, const Scene& scene, const SliceDomain* domain,
                          SurveyCache* surveys = nullptr);

}  // namespace vismo::detail
