// Agreement of a distributed frame's inputs over every rank.
#include "frame/agree.hpp"

#include <algorithm>
#include <limits>

#include "composite/box_overlap.hpp"
#include "composite/wire.hpp"
#include "frame/fingerprint.hpp"
#include "frame/plan.hpp"
#include "frame/survey.hpp"
#include "frame/validation.hpp"
#include "thread_count.hpp"
#include "vismo/error.hpp"

namespace vismo::detail {
namespace {

// Blocks of different ranks may share a face but no cell, whatever the
// scene: an overlap would be drawn twice (depth compositing hides that,
// "over" could not order it). Disjoint blocks with a GridPlacement only
// touch: each renders its owned cells plus the gap cell to the next.
void require_disjoint_rank_blocks(const std::vector<Box3>& boxes, const std::vector<int>& rank) {
  for (std::size_t a = 0; a < boxes.size(); ++a)
    for (std::size_t b = a + 1; b < boxes.size(); ++b)
      if (rank[a] != rank[b] && boxes_overlap(boxes[a], boxes[b]))
        throw InvalidArgument("render_distributed: a block of rank " + std::to_string(rank[a]) + " " +
                              box_string(boxes[a]) + " and a block of rank " + std::to_string(rank[b]) +
                              " " + box_string(boxes[b]) +
                              " overlap; blocks of different ranks may share a face but no cell (ranks that own "
                              "disjoint nodes give each block its GridPlacement, see docs/compositing.md)");
}

ByteBuffer summary_message(const Fingerprint& mine, const FrameSummary& summary, const Scene& scene) {
  ByteWriter out;
  out.put_vector(mine.values);
  out.put_vector(summary.block_boxes);
  out.put<std::uint64_t>(summary.level_moments.size());
  for (const std::vector<Moments>& m : summary.level_moments) out.put_vector(m);
  out.put_vector(summary.slice_extrema);
  out.put<double>(summary.volume_gradient);
  out.put<double>(summary.voxel_length);
  out.put<double>(summary.normal_turn);
  out.put<double>(summary.step_reach);
  out.put<std::uint8_t>(summary.placed ? 1 : 0);
  out.put<std::uint8_t>(scene.output.empty() ? 0 : 1);
  return out.take();
}

// Every rank's summary merged in rank order (each rank's blocks in block
// order): the same as one process given every rank's blocks in rank order,
// so the same bits. Checks that the scenes agree before anything else.
FrameSummary merge_summaries(Communicator& comm, const Fingerprint& mine, const std::vector<ByteBuffer>& messages,
                             const Scene& scene, AgreedFrame& agreed) {
  FrameSummary merged;
  merged.level_moments.resize(scene.isosurfaces.size());
  merged.slice_extrema.assign(scene.slices.size(), ValueRange{std::numeric_limits<double>::infinity(),
                                                              -std::numeric_limits<double>::infinity()});
  std::vector<std::vector<double>> fingerprints;
  std::vector<int> block_rank;  // the rank of each of merged.block_boxes
  for (int r = 0; r < comm.size(); ++r) {
    ByteReader in(messages[static_cast<std::size_t>(r)], "render_distributed set-up");
    fingerprints.push_back(in.get_vector<double>());
    if (r == comm.rank()) agreed.slice_domain.first_local = merged.block_boxes.size();
    for (const Box3& box : in.get_vector<Box3>()) {
      merged.block_boxes.push_back(box);
      block_rank.push_back(r);
    }
    const std::uint64_t surfaces = in.get<std::uint64_t>();
    for (std::uint64_t k = 0; k < surfaces; ++k) {
      const std::vector<Moments> moments = in.get_vector<Moments>();
      if (k < merged.level_moments.size())
        merged.level_moments[k].insert(merged.level_moments[k].end(), moments.begin(), moments.end());
    }
    const std::vector<ValueRange> extrema = in.get_vector<ValueRange>();
    for (std::size_t k = 0; k < std::min(extrema.size(), merged.slice_extrema.size()); ++k) {
      merged.slice_extrema[k].lo = std::min(merged.slice_extrema[k].lo, extrema[k].lo);
      merged.slice_extrema[k].hi = std::max(merged.slice_extrema[k].hi, extrema[k].hi);
    }
    merged.volume_gradient = std::max(merged.volume_gradient, in.get<double>());
    merged.voxel_length = std::max(merged.voxel_length, in.get<double>());
    merged.normal_turn = std::max(merged.normal_turn, in.get<double>());
    merged.step_reach = std::min(merged.step_reach, in.get<double>());
    merged.placed = (in.get<std::uint8_t>() != 0) || merged.placed;
    const bool writes = in.get<std::uint8_t>() != 0;
    if (r == 0) agreed.root_writes = writes;
  }
  // From here on every decision uses data every rank holds alike.
  require_same_scene(mine, fingerprints);
  require_disjoint_rank_blocks(merged.block_boxes, block_rank);
  agreed.slice_domain.boxes = merged.block_boxes;
  return merged;
}

// FramePlan::placed_correction_bound over every rank's blocks: each rank's
// placed_blocks_second, gathered (an error on one rank thrown on every
// rank) and merged. The frame is validated first, as plan_frame does
// before it reads the levels (a level beyond float would overflow).
float agree_placed_correction_bound(Communicator& comm, const std::vector<FieldSet>& blocks, const Scene& scene,
                                    SurveyCache* surveys) {
  std::array<float, 3> mine{0.0f, 0.0f, 0.0f};
  std::string error;
  try {
    validate_frame(scene, blocks);
    const BackendOps* backend = find_backend(scene.options.backend);
    const SurveyOptions options = frame_survey_options(scene, backend ? *backend : scalar_backend_ops(),
                                                       resolve_thread_count(scene.options.threads), surveys);
    mine = placed_blocks_second(select_fields(blocks, scene.isosurfaces.front().field, "scene.isosurfaces[0]"),
                                scene, options);
  } catch (...) {
    error = what_of(std::current_exception());
  }
  ByteWriter out;
  for (const float s : mine) out.put<float>(s);
  std::array<float, 3> second{0.0f, 0.0f, 0.0f};
  for (const ByteBuffer& message : agree_and_gather(comm, error, out.take())) {
    ByteReader in(message, "render_distributed near-miss margin");
    for (float& s : second) s = std::max(s, in.get<float>());
  }
  return placed_correction_bound(second);
}

}  // namespace

std::string what_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what()[0] != '\0' ? x.what() : "unnamed error";
  } catch (...) {
    return "an exception that is not a std::exception";
  }
}

AgreedFrame agree_frame(Communicator& comm, const std::vector<FieldSet>& blocks, const Scene& scene,
                        const CompositeOptions& options, SurveyCache* surveys) {
  const Fingerprint mine = fingerprint(scene, options);
  FrameSummary summary;
  std::string error;
  try {
    summary = summarize_blocks(blocks, scene, resolve_thread_count(scene.options.threads), surveys);
  } catch (...) {
    error = what_of(std::current_exception());
  }
  AgreedFrame agreed;
  agreed.volume_gradient_seconds = summary.volume_gradient_seconds;
  for (const Box3& b : summary.block_boxes) agreed.box = agreed.box ? union_box(*agreed.box, b) : b;
  const std::vector<ByteBuffer> messages = agree_and_gather(comm, error, summary_message(mine, summary, scene));
  const FrameSummary merged = merge_summaries(comm, mine, messages, scene, agreed);
  if (merged.block_boxes.empty()) throw InvalidArgument("render_distributed: no rank has a block to render");
  agreed.scene = resolve_scene(scene, merged);
  if (checks_placed_near_misses(agreed.scene) && merged.placed)
    agreed.placed_correction_bound = agree_placed_correction_bound(comm, blocks, agreed.scene, surveys);
  return agreed;
}

}  // namespace vismo::detail
