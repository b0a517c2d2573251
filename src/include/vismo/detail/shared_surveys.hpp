// For vismo::Renderer (internal, never installed): the frames of one publish
// rendered with one store of block surveys, so that its scenes and views of
// the same field survey each block once per macro cell size and level set.
// The images are those of render_blocks and render_distributed, bit for bit.
#pragma once

#include <memory>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/composite.hpp"
#include "vismo/field_set.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

class SurveyCache;

/// An empty store. Drop it before the fields' arrays may change.
std::shared_ptr<SurveyCache> make_survey_cache();

/// render_blocks with the surveys of `surveys` (made on first use).
RenderResult render_blocks_sharing(const std::vector<FieldSet>& blocks, const Scene& scene, SurveyCache& surveys);

/// render_distributed with the surveys of `surveys` (of this rank's blocks).
DistributedRenderResult render_distributed_sharing(Communicator& comm, const std::vector<FieldSet>& blocks,
                                                   const Scene& scene, const CompositeOptions& options,
                                                   SurveyCache& surveys);

}  // namespace vismo::detail
