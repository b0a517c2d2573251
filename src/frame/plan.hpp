// Stage 1 of a frame, the plan: what the data says about the scene
// (summarize_blocks), the scene with its levels, slice ranges and camera
// resolved from that (resolve_scene), validated once, and the choices the
// later stages read: the backend, batch size, threads, which marcher.
#pragma once

#include <chrono>
#include <limits>
#include <vector>

#include "backends.hpp"
#include "slice_pass.hpp"
#include "vismo/camera.hpp"
#include "vismo/field_set.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/scene.hpp"
#include "vismo/statistics.hpp"

namespace vismo::detail {

class SurveyCache;
struct AgreedFrame;

using FrameClock = std::chrono::steady_clock;

/// Seconds from `start` to now.
inline double seconds_since(FrameClock::time_point start) {
  return std::chrono::duration<double>(FrameClock::now() - start).count();
}

/// What resolving a scene needs from the data: of this process's blocks
/// (summarize_blocks), or of every rank's, merged in rank order (agree_frame).
struct FrameSummary {
  /// World box of each block, in block (then rank) order.
  std::vector<Box3> block_boxes;
  /// Per isosurface given as a statistic: the moments of its field in each
  /// block, in block order (empty for the others). Merged in this order, so
  /// one process and any split over ranks get the same bits.
  std::vector<std::vector<Moments>> level_moments;
  /// Per slice: its field's extrema, or its own range (slice_field_extrema).
  std::vector<ValueRange> slice_extrema;
  /// Seconds spent on slice_extrema (the slices stage's value ranges).
  double slice_range_seconds = 0;
  /// With an automatic volume step: the volume field's longest gradient
  /// over the values its transfer function shows (visible_gradient), and
  /// the longest voxel edge (world), over the blocks; 0 otherwise.
  double volume_gradient = 0;
  double voxel_length = 0;
  /// With an automatic volume step and shading: the normals' largest turn
  /// across a cell over those values (visible_normal_turn), radians; 0
  /// otherwise.
  double normal_turn = 0;
  /// Seconds spent on volume_gradient and normal_turn.
  double volume_gradient_seconds = 0;
  /// With an automatic volume step: 1 where a block of disjoint ownership
  /// has a neighbour below it, infinite otherwise. Such blocks march the
  /// global lattice, whose segments reach up to a step below their block
  /// and whose seams are closed at steps of at most a voxel
  /// (docs/compositing.md): the automatic step stops there.
  double step_reach = std::numeric_limits<double>::infinity();
  /// With near-miss checks of isosurfaces of one field
  /// (checks_placed_near_misses): whether a block of their field has a
  /// GridPlacement (their margin is then the frame's, placed_blocks_second).
  bool placed = false;
};

/// The summary of these blocks, its automatic step's gradients taken from
/// `surveys` (null: made here). Throws InvalidArgument naming the key of a
/// field no block has, or the field and node of a non-finite value.
FrameSummary summarize_blocks(const std::vector<FieldSet>& blocks, const Scene& scene, int threads,
                              SurveyCache* surveys);

/// `scene` with its statistic levels, absent slice ranges and (when none
/// is given) the camera resolved from `summary`.
Scene resolve_scene(const Scene& scene, const FrameSummary& summary);

/// Everything the later stages of one layer read.
struct FramePlan {
  FrameClock::time_point start;
  const std::vector<FieldSet>* field_sets = nullptr;
  /// Resolved and validated: levels, slice ranges and camera set.
  Scene scene;
  Camera camera;
  /// The isosurfaces' field of each block.
  std::vector<AnyField> blocks;
  /// Where slice points may lie: these blocks, or every rank's.
  SliceDomain slice_domain;
  const BackendOps* backend = nullptr;
  int batch_size = 0;
  int threads = 1;
  /// The mixed-scene marcher draws it (a volume, translucent slices,
  /// isosurfaces of several fields), else the isosurface one.
  bool mixed = false;
  /// Anything to march (else only opaque slices are drawn).
  bool marches = false;
  IsoParams iso;
  /// Voxels between samples: options.volume_step for a volume without
  /// isosurfaces, else options.step.
  float step = 1.0f;
  double slice_range_seconds = 0;
  double volume_gradient_seconds = 0;
  /// The near-miss margin of blocks with a GridPlacement, which march the
  /// global lattice (quadratic_correction_bound of placed_blocks_second
  /// over every block of the frame, of every rank): one margin for every
  /// block and the assembled grid alike. Negative: none is placed, or the
  /// scene makes no such checks.
  float placed_correction_bound = -1.0f;
};

/// The plan of this process's layer of `scene` over `blocks`: resolved
/// from these blocks' summary (a scene the distributed renderer resolved
/// from every rank's leaves nothing to resolve), with the slices' domain
/// and the placed blocks' margin of `agreed` (null: these blocks'), with
/// the gradients of `surveys` (null: made here). Throws InvalidArgument
/// naming the key of the first value that cannot be drawn.
FramePlan plan_frame(const std::vector<FieldSet>& blocks, const Scene& scene, const AgreedFrame* agreed,
                     SurveyCache* surveys);

/// Whether the scene's near-miss checks over placed blocks take the
/// frame's margin (FramePlan::placed_correction_bound): isosurfaces of one
/// field alone (the isosurface marcher), with HitCorrection::quadratic.
bool checks_placed_near_misses(const Scene& scene);

/// Whether a block of the scene's isosurfaces' field has a GridPlacement.
/// Throws InvalidArgument naming the key if a block lacks the field.
bool isosurface_field_placed(const std::vector<FieldSet>& blocks, const Scene& scene);

}  // namespace vismo::detail
