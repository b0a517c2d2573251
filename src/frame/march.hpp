// Stage 4 of a frame, ray casting: per band of the image, the surveyed
// blocks front to back, each block's screen tiles in the band taken by
// worker threads that queue a tile's rays (stage 3) and march them in their
// persistent batches.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "vismo/detail/frame_band.hpp"
#include "frame/plan.hpp"
#include "frame/queue.hpp"
#include "frame/survey.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/image.hpp"
#include "vismo/stats.hpp"

namespace vismo::detail {

/// The marching of one frame, band after band: one marcher per worker
/// thread of the plan's backend, and each block's active cells binned by
/// screen tile once, on the first band the block shows in (the projection
/// of the cells is the frame's, the ray queues are the band's).
class FrameMarch {
 public:
  FrameMarch(const FramePlan& plan, const SurveyedBlocks& survey);

  /// Marches the blocks of the survey, front to back, into `layer` (band
  /// `band`'s layer), rays stopping at `clip_depth` (per pixel of the band,
  /// or null), with HitArithmetic::float64's polish after each block. Adds
  /// the ray queue, ray casting and compaction stage times and the march
  /// counters to `stats`.
  void march_band(const FrameBand& band, const float* clip_depth, Image& layer, RenderStats& stats);

 private:
  // A block's screen footprint, its tiles and its active cells binned by them.
  struct BinnedBlock {
    bool binned = false;
    PixelRect footprint;
    int tx0 = 0, ty0 = 0, tiles_x = 0, tiles_y = 0;
    CellFootprints cells;
  };
  const BinnedBlock& binned(std::size_t block_index, RenderStats& stats);

  const FramePlan& plan_;
  const SurveyedBlocks& survey_;
  std::vector<std::unique_ptr<Marcher>> marchers_;
  std::vector<BinnedBlock> binned_;  // per block of the survey
};

}  // namespace vismo::detail
