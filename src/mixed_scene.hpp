// Planning of mixed scenes (a volume, isosurfaces of several fields,
// translucent slices): which fields the marcher samples, the tables it
// reads, and which macro cells it marches. Internal to the renderer.
#pragma once

#include <cstdint>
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

/// The narrowest value range a value table may span: its nodes per unit
/// value, 255 / span, must stay finite in float.
inline constexpr double kSmallestTableSpan = 1e-30;

/// A slice the mixed-scene marcher meets (opaque ones are drawn before).
inline bool translucent(const Slice& s) { return s.opacity < 1.0f; }

/// True when the scene needs the mixed-scene marcher: a volume, a
/// translucent slice, or isosurfaces naming different fields. Other scenes
/// keep the isosurface-only path.
bool needs_scene_marcher(const Scene& scene);

/// A ValueTable with its storage.
struct OwnedValueTable {
  std::vector<float> red, green, blue, extinction;
  ValueTable view;
};

/// What every block of a mixed scene shares: field names in SceneGrids
/// order, the transfer function's table and non-zero intervals, slice colour
/// tables and the SceneParams before per-block plane placement.
struct ScenePlan {
  std::vector<std::string> field_names;
  std::vector<std::string> field_keys;  ///< the scene key that first named each field
  OwnedValueTable transfer;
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

/// One block of a mixed scene: its fields, tables, active macro cells and
/// the SceneParams with its slice planes in the block's index space.
struct MixedBlock {
  AnySceneGrids grids;
  BlockFrame frame;
  BlockTable table;  ///< of field 0, whose macro grid every field shares
  CellMarks active_cells;
  SceneParams params;
};

/// The block survey of a mixed scene: a block table per field, OR-ed into
/// the macro cells the scene must march (a level in range, a non-zero
/// extinction in range, a slice plane through the cell). `survey_rows` is
/// the backend's rows fold.
MixedBlock prepare_mixed_block(const ScenePlan& plan, const FieldSet& set, int block_size, int threads,
                               SurveyRowsFloat survey_rows);

}  // namespace vismo::detail
