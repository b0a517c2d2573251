// Stage 4 of a frame, ray casting: the surveyed blocks front to back, each
// block's screen tiles taken by worker threads that queue a tile's rays
// (stage 3) and march them in their persistent batches.
#pragma once

#include "frame/plan.hpp"
#include "frame/survey.hpp"
#include "vismo/image.hpp"
#include "vismo/stats.hpp"

namespace vismo::detail {

/// Marches the blocks of `survey` into `image` through the plan's
/// backend's marchers, rays stopping at `clip_depth` (per pixel, or null),
/// with HitArithmetic::float64's polish after each block. Sets the ray
/// queue, ray casting and compaction stage times and the march counters of
/// `stats`.
void march_blocks(const FramePlan& plan, const SurveyedBlocks& survey, const float* clip_depth, Image& image,
                  RenderStats& stats);

}  // namespace vismo::detail
