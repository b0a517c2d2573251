// Planning of mixed scenes (a volume, isosurfaces of several fields,
// translucent slices): which fields the marcher samples, the tables it
// reads, and which macro cells it marches. Internal to the renderer.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "vismo/detail/block_table.hpp"
#include "vismo/camera.hpp"
#include "vismo/field_set.hpp"
#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

class SurveyCache;

/// The narrowest value range a value table may span: its nodes per unit
/// value, 255 / span, must stay finite in float.
inline constexpr double kSmallestTableSpan = 1e-30;

/// Pre-integration takes the trapezoidal rule over segments whose ends'
/// values lie within this many transfer-table cells: there the difference
/// of two running integrals keeps fewer than about 1e-4 of the segment's
/// optical depth in float (docs/accuracy.md).
inline constexpr double kPreintegrationCells = 2.0;

/// A slice the mixed-scene marcher meets (opaque ones are drawn before).
inline bool translucent(const Slice& s) { return s.opacity < 1.0f; }

/// Whether the scene marches by options.volume_step: a volume without
/// isosurfaces (which set the step otherwise).
inline bool steps_by_volume_step(const Scene& scene) { return scene.volume && scene.isosurfaces.empty(); }

/// Whether the scene's volume is pre-integrated (VolumeIntegration::automatic:
/// when it steps by volume_step).
bool preintegrates(const Scene& scene);

/// True when the scene needs the mixed-scene marcher: a volume, a
/// translucent slice, or isosurfaces naming different fields. Other scenes
/// keep the isosurface-only path.
bool needs_scene_marcher(const Scene& scene);

/// A ValueTable with its storage.
struct OwnedValueTable {
  std::vector<float> rows;
  ValueTable view;
};

/// What every block of a mixed scene shares: field names in SceneGrids
/// order, the transfer function's table and non-zero intervals, slice colour
/// tables and the SceneParams before per-block plane placement.
struct ScenePlan {
  std::vector<std::string> field_names;
  std::vector<std::string> field_keys;  ///< the scene key that first named each field
  OwnedValueTable transfer;
  /// The transfer table's running integrals (VolumeIntegration::preintegrated).
  OwnedValueTable integrals;
  /// Value intervals where the resampled extinction may be non-zero.
  std::vector<std::pair<float, float>> visible_values;
  std::vector<OwnedValueTable> slice_colors;
  std::vector<Plane> slice_planes;  ///< world, unit normals
  SceneParams params;
};

/// Plans a mixed scene over this rank's blocks (ranges of translucent slices
/// without one come from these blocks). `iso` holds the isosurfaces and
/// shading in kernel form.
ScenePlan plan_scene(const Scene& scene, const std::vector<FieldSet>& blocks, const IsoParams& iso);

using AnySceneGrids = std::variant<SceneGrids<float>, SceneGrids<double>>;

/// What a block survey reads beyond the macro cells' ranges and marks.
struct SurveyOptions {
  int block_size = kAutomaticBlockSize;  ///< RenderOptions::block_size (0: the whole block)
  bool adaptive_step = false;  ///< the fields' neighbour differences (adaptive stepping)
  /// Second differences of the isosurfaces' fields: the near-miss margins
  /// (ActiveGrid::correction_bound, or SceneParams::near_margin in a mixed scene).
  bool near_misses = false;
  /// The near-miss margin of blocks with a GridPlacement
  /// (FramePlan::placed_correction_bound; negative: none), which such
  /// blocks of isosurfaces of one field take instead of their own bound.
  float placed_correction_bound = -1.0f;
  /// A volume alone may take coarser macro cells than block_size's 4
  /// (volume_table) with RenderOptions::block_size automatic, at a volume
  /// step of at least two voxels, where its transfer function's largest
  /// extinction (this, per world length; negative: not such a scene) takes
  /// at most kMostCoarseCellDepth of optical depth across a voxel.
  double coarse_volume_extinction = -1.0;
  int threads = 1;
  /// The backend's survey folds (BackendOps::survey_rows, box_differences).
  SurveyRowsFloat survey_rows = nullptr;
  BoxDifferencesFloat box_differences = nullptr;
  /// The surveys of the publish this frame belongs to (null: none), which
  /// hold each field's survey for these levels once made.
  SurveyCache* surveys = nullptr;
};

/// The macro cells' edge a survey of a block of `nodes` takes for
/// RenderOptions::block_size `block_size`: the whole block for 0, 4 for
/// kAutomaticBlockSize (which a volume alone may coarsen, volume_table).
int survey_edge(int block_size, const Dims3& nodes);

/// One block as surveyed: its fields, block table, active macro cells and
/// the SceneParams with its slice planes in the block's index space and,
/// for adaptive stepping, its bounds.
struct SurveyedBlock {
  AnySceneGrids grids;
  BlockFrame frame;
  /// Of field 0, whose macro grid every field shares; with a SurveyCache,
  /// the cache's (shared, never copied).
  std::shared_ptr<const BlockTable> table;
  /// The cache's marks when the scene's are those of one field's levels
  /// alone, else the block's own.
  std::shared_ptr<const CellMarks> active_cells;
  SceneParams params;
  /// ActiveGrid::correction_bound (isosurfaces of one field, near_misses).
  float correction_bound = 0.0f;
};

/// The block survey of any scene, driven by what it draws: per field one
/// pass (survey_active_cells) for its block table and the macro cells
/// where one of its isosurfaces' levels lies, OR-ed with the cells where
/// the volume's field can have non-zero extinction and those a translucent
/// slice's plane passes through. With options.adaptive_step, the
/// neighbour differences over those cells of each field an isosurface or
/// the volume reads (SceneParams::max_difference; isosurfaces of one field
/// alone read them in the same pass, as the near-miss bound). With
/// options.near_misses, the second differences of each isosurface's field
/// over the cells holding that field's levels: the near-miss margins
/// (correction_bound for isosurfaces of one field alone, else
/// SceneParams::near_margin). A placed block of isosurfaces of one field
/// alone takes options.placed_correction_bound instead, and marks every
/// macro cell whose values come within it of a level.
SurveyedBlock survey_block(const ScenePlan& plan, const FieldSet& set, const SurveyOptions& options);

/// For isosurfaces of one field (`levels`) over a block with a
/// GridPlacement: the block's part of the frame's near-miss margin
/// (level_cell_second_differences over the macro cells its survey marks),
/// surveyed as survey_block surveys it (with options.surveys, once for
/// both). Zeros for a block without a placement.
std::array<float, 3> placed_level_second(const AnyField& field, const float* levels, int count,
                                         const SurveyOptions& options);

}  // namespace vismo::detail
