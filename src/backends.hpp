// The backend interface: every operation of a frame that a backend may do
// its own way, as one table per backend. A render looks its table up once
// (the plan) and hands it down, so the backend it names is the only one
// whose code runs. Backends define their tables (backends/*), the generated
// registry (backend_registry.cpp.in) lists the ones compiled in, and the
// library core only reads them.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "vismo/detail/active_run_search.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/normal_turn_row.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/detail/slice_rows.hpp"
#include "vismo/detail/visible_gradient_row.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// The field of a block at `count` index-space points (a multiple of
/// kMaxSimdLanes), see kernels/slice.hpp.
template <class T>
using SamplePoints = void (*)(const GridAccess<T>& grid, const float* x, const float* y, const float* z,
                              std::size_t count, float* out);

/// SamplePoints for a float grid that checks the cells' values as it reads
/// them (kernels/slice.hpp, sample_points_checked): false when a corner
/// lies beyond `largest` in magnitude (or is NaN or infinite), the samples
/// then meaningless, and nothing raised.
using CheckedSamplePoints = bool (*)(const GridAccess<float>& grid, const float* x, const float* y, const float* z,
                                     std::size_t count, float largest, float* out);

/// One backend's operations. Those of the ray queue, the block survey and
/// the automatic step's gradient and normals' turn must agree bit for bit with the scalar reference (the per-target tests
/// hold them to it), so every backend builds the same queue and the same
/// block tables; the marchers and slice samples are the backends' own.
struct BackendOps {
  Backend id;
  const char* name;
  /// The instruction set the backend runs on this CPU.
  std::string (*simd_target)();

  /// Block survey: the rows fold and the neighbour-difference fold over
  /// unit-stride float nodes (survey_rows_float, box_differences_float).
  SurveyRowsFloat survey_rows;
  BoxDifferencesFloat box_differences;
  /// The automatic volume step's gradient over unit-stride float rows
  /// (visible_gradient_row_float).
  VisibleGradientRowFloat visible_gradient_row;
  /// With shading, its normals' turn over unit-stride float rows
  /// (visible_normal_turn_row_float).
  VisibleNormalTurnRowFloat visible_normal_turn_row;

  /// Ray queue: a tile row's ray set-up (setup_row_rays; setup_lattice_rows
  /// for blocks in their global frame) and the batched traversal of the
  /// active macro cells (next_active_runs), which the marchers also use
  /// through ActiveGrid::search_runs.
  RowRaySetup row_ray_setup;
  LatticeRowSetup lattice_row_setup;
  ActiveRunSearch active_run_search;

  /// Opaque slices: a row's nearest slice points (setup_slice_row, which
  /// the others must agree with bit for bit) and the samples over the
  /// backend's lane ops (kernels::sample_points_checked for float grids,
  /// kernels::sample_points for double ones, whose cells are checked first).
  SliceRowSetup slice_row_setup;
  CheckedSamplePoints sample_points_float;
  SamplePoints<double> sample_points_double;

  /// A marcher for scenes of `kind` at the given batch size (in [1,
  /// kMaxBatchSize]): isosurfaces of one field, or mixed scenes (volume,
  /// several fields, translucent slices).
  std::unique_ptr<Marcher> (*make_marcher)(int batch_size, MarchKind kind);
};

/// The scalar backend, the reference for all others (part of the core).
const BackendOps& scalar_backend_ops();

/// Every backend compiled into this build, scalar first. Defined by the
/// registry that the build generates from the backends it compiles.
const std::vector<const BackendOps*>& compiled_backends();

/// The table of `backend` (automatic: the configured default); nullptr
/// when it is not compiled into this build.
const BackendOps* find_backend(Backend backend);

}  // namespace vismo::detail
