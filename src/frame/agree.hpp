// The agree step of a distributed frame: every rank's summary of its blocks
// (frame/plan.hpp) gathered and merged in rank order, checked to come from
// the same scene, and the scene resolved from it, alike on every rank; the
// plan of each rank's layer then has nothing left to resolve.
#pragma once

#include <exception>
#include <optional>
#include <string>
#include <vector>

#include "slice_pass.hpp"
#include "vismo/communicator.hpp"
#include "vismo/composite.hpp"
#include "vismo/field_set.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

class SurveyCache;

/// The message of an exception, for agree_and_gather.
std::string what_of(const std::exception_ptr& e);

struct AgreedFrame {
  /// Levels, slice ranges and camera resolved over every rank's blocks.
  Scene scene;
  /// Every rank's block boxes, in rank order, then block order.
  SliceDomain slice_domain;
  /// The world box of this rank's blocks (none without blocks).
  std::optional<Box3> box;
  /// Rank 0's scene names an output.
  bool root_writes = false;
  /// FramePlan::placed_correction_bound over every rank's blocks.
  float placed_correction_bound = -1.0f;
  /// Seconds this rank spent on the automatic volume step's gradient.
  double volume_gradient_seconds = 0;
};

/// Collective. Throws InvalidArgument on every rank alike when any rank's
/// blocks could not be summarised, the ranks' scenes or composite options
/// differ (naming the key and the ranks), blocks of different ranks
/// overlap, or no rank has a block. The automatic step's gradients come
/// from `surveys` (null: made here).
AgreedFrame agree_frame(Communicator& comm, const std::vector<FieldSet>& blocks, const Scene& scene,
                        const CompositeOptions& options, SurveyCache* surveys);

}  // namespace vismo::detail
