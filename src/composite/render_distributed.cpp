// render_distributed(): the stages of one process's frame with steps of
// agreement between them: agree (the inputs: scene, camera, levels and
// slice ranges over every rank), plan and survey this rank's blocks once,
// then band after band of the image render (this rank's layer of the band,
// as one process renders its own, one band ahead of the compositing) and
// composite it over the ranks, merge
// (the statistics), and output on the image's rank. Every step that can fail on one rank is followed by an
// agreement, so an error anywhere reaches every rank instead of leaving
// some in a collective.
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "box_overlap.hpp"
#include "frame/agree.hpp"
#include "frame/band_pipeline.hpp"
#include "frame/composite.hpp"
#include "frame/ghost_layers.hpp"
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

// What compositing did over the bands of a frame: the sums, and the region
// in image coordinates.
void add_band_composite(CompositeStats& total, const CompositeStats& band_stats, const detail::FrameBand& band) {
  total.strategy = band_stats.strategy;
  total.op = band_stats.op;
  total.seconds += band_stats.seconds;
  total.exchange_seconds += band_stats.exchange_seconds;
  total.gather_seconds += band_stats.gather_seconds;
  total.bytes_sent += band_stats.bytes_sent;
  total.gather_bytes_sent += band_stats.gather_bytes_sent;
  total.messages_sent += band_stats.messages_sent;
  total.active_pixels_sent += band_stats.active_pixels_sent;
  const PixelRect r = band_stats.region;
  if (!r.empty()) total.region = detail::union_rect(total.region, {r.x0, r.y0 + band.y0, r.x1, r.y1 + band.y0});
}

// This rank's layer of `band`, the next of `layers` (none without blocks,
// or where its blocks do not show), after every rank agreed that its layer
// was drawn.
LayerContribution band_contribution(Communicator& comm, detail::BandPipeline& layers, const detail::FrameBand& band,
                                    PixelRect bounds, const std::optional<Box3>& box) {
  LayerContribution contribution{Image(), band.to_band(intersect(bounds, band.rect())), box};
  std::string error;
  try {
    contribution.layer = layers.next();
  } catch (...) {
    error = detail::what_of(std::current_exception());
  }
  agree_and_gather(comm, error, {});
  return contribution;
}

// The frame of the `agreed` scene band by band: each band's layers
// composited over the ranks and, where the image is received, flattened and
// handed to `consume`. With `surveys` null, each frame surveys its blocks
// itself. `completed`: the ghost layers this call fetched, for the statistics.
DistributedRenderResult render_distributed_in_bands(Communicator& comm, const detail::AgreedFrame& agreed,
                                                    const std::vector<FieldSet>& blocks, const Scene& scene,
                                                    const CompositeOptions& options, detail::SurveyCache* surveys,
                                                    const detail::BandConsumer& consume,
                                                    const detail::CompletedBlocks* completed = nullptr) {
  const detail::FrameClock::time_point start = detail::FrameClock::now();

  std::optional<detail::LayerFrame> frame;
  std::string error;
  try {
    if (!blocks.empty()) frame.emplace(blocks, agreed.scene, &agreed, surveys);
  } catch (...) {
    error = detail::what_of(std::current_exception());
  }
  agree_and_gather(comm, error, {});

  const PixelRect bounds = layer_bounds(agreed, blocks.size());
  const std::optional<Box3> box = blocks.empty() ? std::nullopt : agreed.box;
  const CompositeOperator op = detail::composite_operator(agreed.scene, options.mode);
  DistributedRenderResult result;
  double compositing_seconds = 0;
  // Band k + 1 renders on a helper thread while this one composites band k
  // (the MPI calls stay on this thread).
  detail::BandPipeline layers(
      detail::frame_bands(scene.width, scene.height, agreed.scene.options.band_rows),
      [&frame, bounds](const detail::FrameBand& band) {
        return frame && !intersect(bounds, band.rect()).empty() ? frame->render_band(band) : Image();
      });
  for (const detail::FrameBand& band : layers.bands()) {
    LayerContribution contribution = band_contribution(comm, layers, band, bounds, box);
    const detail::FrameClock::time_point t_composite = detail::FrameClock::now();
    CompositeStats band_stats;
    Image pixels = composite_layers(comm, std::move(contribution), *agreed.scene.camera, band.width, band.rows(), op,
                                    options, &band_stats);
    add_band_composite(result.composite, band_stats, band);
    if (pixels.width() != 0) detail::composite_background(pixels, scene);
    compositing_seconds += detail::seconds_since(t_composite);
    if (pixels.width() != 0) consume(band, std::move(pixels));
  }
  RenderStats local = frame ? frame->stats() : RenderStats{};
  local.stages.volume_gradient = agreed.volume_gradient_seconds;
  if (completed) detail::add_ghost_stats(local, *completed);
  result.stats = detail::merge_rank_stats(comm, "", local, blocks.size());
  result.stats.pixels = static_cast<std::uint64_t>(scene.width) * static_cast<std::uint64_t>(scene.height);
  result.stats.stages.compositing = compositing_seconds;
  result.stats.total = detail::seconds_since(start);
  return result;
}

// render_distributed_in_bands with the bands put together into the image,
// which its rank writes to scene.output.
DistributedRenderResult render_distributed_surveyed(Communicator& comm, const std::vector<FieldSet>& caller_blocks,
                                                    const Scene& scene, const CompositeOptions& options,
                                                    detail::SurveyCache* surveys) {
  const detail::FrameClock::time_point start = detail::FrameClock::now();
  const detail::CompletedBlocks completed = detail::complete_ghost_layers(comm, caller_blocks, scene);
  const std::vector<FieldSet>& blocks = completed.blocks;
  std::unique_ptr<detail::SurveyCache> own_surveys;
  try {
    own_surveys = detail::frame_surveys(blocks, scene, surveys);
  } catch (...) {
    // (A block without the scene's field: agree_frame names it on every rank.)
  }
  if (own_surveys) surveys = own_surveys.get();
  const detail::AgreedFrame agreed = detail::agree_frame(comm, blocks, scene, options, surveys);
  detail::BandAssembly image;
  DistributedRenderResult result =
      render_distributed_in_bands(comm, agreed, blocks, scene, options, surveys, std::ref(image), &completed);
  result.image = image.take();
  result.stats.stages.output =
      detail::write_output_on_rank(comm, result.image, scene, options.image_rank, agreed.root_writes);
  result.stats.total = detail::seconds_since(start);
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
                                                           SurveyCache& surveys, const BandConsumer& consume) {
  const FrameClock::time_point start = FrameClock::now();
  const AgreedFrame agreed = agree_frame(comm, blocks, scene, options, &surveys);
  DistributedRenderResult result = render_distributed_in_bands(comm, agreed, blocks, scene, options, &surveys, consume);
  result.stats.total = seconds_since(start);
  return result;
}

}  // namespace vismo
