// render_distributed(): the stages of one process's frame with three steps
// of agreement between them: agree (the inputs: scene, camera, levels and
// slice ranges over every rank), render (this rank's layer, as one process
// renders its own), merge (the statistics), then compositing and output on
// the image's rank. Every step that can fail on one rank is followed by an
// agreement, so an error anywhere reaches every rank instead of leaving
// some in a collective.
#include <exception>
#include <string>
#include <vector>

#include "box_overlap.hpp"
#include "frame/agree.hpp"
#include "frame/composite.hpp"
#include "frame/layer.hpp"
#include "frame/merge.hpp"
#include "frame/output.hpp"
#include "frame/plan.hpp"
#include "vismo/composite.hpp"
#include "vismo/detail/shared_surveys.hpp"

namespace vismo {
namespace {

// The screen rectangle of this rank's blocks, outside which its layer is empty.
PixelRect layer_bounds(const detail::AgreedFrame& agreed, std::size_t blocks) {
  PixelRect bounds;
  const Scene& scene = agreed.scene;
  for (std::size_t k = 0; k < blocks; ++k)
    bounds = detail::union_rect(bounds, detail::screen_footprint(*scene.camera, scene.width, scene.height,
                                                 agreed.slice_domain.boxes[agreed.slice_domain.first_local + k]));
  return bounds;
}

// With `surveys` null, each frame surveys its blocks itself.
DistributedRenderResult render_distributed_surveyed(Communicator& comm, const std::vector<FieldSet>& blocks,
                                                    const Scene& scene, const CompositeOptions& options,
                                                    detail::SurveyCache* surveys) {
  const detail::FrameClock::time_point start = detail::FrameClock::now();
  const detail::AgreedFrame agreed = detail::agree_frame(comm, blocks, scene, options);

  RenderResult local;
  std::string error;
  try {
    if (!blocks.empty()) local = detail::render_layer(blocks, agreed.scene, &agreed.slice_domain, surveys);
  } catch (...) {
    error = detail::what_of(std::current_exception());
  }
  DistributedRenderResult result;
  result.stats = detail::merge_rank_stats(comm, error, local.stats, blocks.size());
  RenderStats& stats = result.stats;
  stats.pixels = static_cast<std::uint64_t>(scene.width) * static_cast<std::uint64_t>(scene.height);

  const detail::FrameClock::time_point t_composite = detail::FrameClock::now();
  LayerContribution contribution{std::move(local.image), layer_bounds(agreed, blocks.size()),
                                 blocks.empty() ? std::nullopt : agreed.box};
  result.image = composite_layers(comm, std::move(contribution), *agreed.scene.camera, scene.width, scene.height,
                                  detail::composite_operator(agreed.scene, options.mode), options,
                                  &result.composite);
  if (result.image.width() != 0) detail::composite_background(result.image, scene);
  stats.stages.compositing = detail::seconds_since(t_composite);

  stats.stages.output =
      detail::write_output_on_rank(comm, result.image, scene, options.image_rank, agreed.root_writes);
  stats.total = detail::seconds_since(start);
  return result;
}

}  // namespace

DistributedRenderResult render_distributed(Communicator& comm, const std::vector<AnyField>& blocks,
                                           const Scene& scene, const CompositeOptions& options) {
  return render_distributed(comm, one_field_per_block(blocks), scene, options);
}

DistributedRenderResult render_distributed(Communicator& comm, const std::vector<FieldSet>& blocks,
                                           const Scene& scene, const CompositeOptions& options) {
  return render_distributed_surveyed(comm, blocks, scene, options, nullptr);
}

DistributedRenderResult detail::render_distributed_sharing(Communicator& comm, const std::vector<FieldSet>& blocks,
                                                           const Scene& scene, const CompositeOptions& options,
                                                           SurveyCache& surveys) {
  return render_distributed_surveyed(comm, blocks, scene, options, &surveys);
}

}  // namespace vismo
