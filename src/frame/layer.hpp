// This process's layer of a frame, stage after stage: plan and survey once
// for the frame, then per band of the image the opaque slices, the ray
// queue and ray casting, and the slices blended under.
#pragma once

#include <memory>
#include <vector>

#include "frame/march.hpp"
#include "frame/plan.hpp"
#include "frame/survey.hpp"
#include "frame/survey_cache.hpp"
#include "slice_pass.hpp"
#include "vismo/detail/frame_band.hpp"
#include "vismo/field_set.hpp"
#include "vismo/render.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

class SurveyCache;

/// One process's layer of one frame, rendered band by band.
class LayerFrame {
 public:
  /// Plans and surveys the frame of `scene` over `blocks`, with what every
  /// rank's blocks say given (nullptr: these blocks): render_distributed
  /// passes what agree_frame made of them, and the scene it resolved. `surveys` (may
  /// be null): the block surveys of the publish this frame belongs to.
  LayerFrame(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
             SurveyCache* surveys);

  /// The bands of the image, options.band_rows rows each.
  std::vector<FrameBand> bands() const;

  /// The layer of `band` (premultiplied RGBA and depth, not flattened).
  Image render_band(const FrameBand& band);

  /// The statistics of the frame's stages so far, with its totals.
  RenderStats stats() const;

  const Scene& scene() const { return plan_.scene; }

 private:
  const std::vector<FieldSet>& blocks_;
  // The publish's surveys, or the frame's own where its plan surveys
  // blocks before its survey stage does (frame_surveys).
  std::unique_ptr<SurveyCache> own_surveys_;
  SurveyCache* surveys_;
  RenderStats stats_;  // before the plan and survey, which time themselves into it
  FramePlan plan_;
  SurveyedBlocks survey_;
  FrameMarch march_;
};

/// A SurveyCache for a frame of `scene` over `blocks` without a publish's
/// (`surveys` null) whose placed blocks' near-miss margin is read from
/// their surveys (placed_blocks_second) before the survey stage makes them
/// again; null otherwise.
std::unique_ptr<SurveyCache> frame_surveys(const std::vector<FieldSet>& blocks, const Scene& scene,
                                           SurveyCache* surveys);

/// render_local() with what every rank's blocks say given: every band of the
/// LayerFrame, put together.
RenderResult render_layer(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
                          SurveyCache* surveys = nullptr);

}  // namespace vismo::detail
