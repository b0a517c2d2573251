// For vismo::Renderer (internal, never installed): the frames of one publish
// rendered with one store of block surveys, so that its scenes and views of
// the same field survey each block once per macro cell size and level set.
// The images are those of render_blocks and render_distributed, bit for bit,
// handed over band by band so that only one band's float pixels are alive.
#pragma once

#include <memory>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/composite.hpp"
#include "vismo/detail/frame_band.hpp"
#include "vismo/field_set.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

class SurveyCache;

/// An empty store. Drop it before the fields' arrays may change.
std::shared_ptr<SurveyCache> make_survey_cache();

/// render_blocks with the surveys of `surveys` (made on first use), its
/// image handed band by band (options.band_rows), each flattened onto the
/// background, to `consume`; the result's image is empty and nothing is
/// written.
RenderResult render_blocks_sharing(const std::vector<FieldSet>& blocks, const Scene& scene, SurveyCache& surveys,
                                   const BandConsumer& consume);

/// render_distributed with the surveys of `surveys` (of this rank's
/// blocks), its image handed band by band, each composited over the ranks
/// and flattened, to `consume` on options.image_rank (every rank with
/// image_on_every_rank); the result's image is empty and nothing is written.
DistributedRenderResult render_distributed_sharing(Communicator& comm, const std::vector<FieldSet>& blocks,
                                                   const Scene& scene, const CompositeOptions& options,
                                                   SurveyCache& surveys, const BandConsumer& consume);

}  // namespace vismo::detail
