// The table of compiled backends the renderer chooses from at run time.
#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// The field of a block at `count` index-space points (a multiple of
/// kMaxSimdLanes), see kernels/slice.hpp.
template <class T>
using SamplePoints = void (*)(const GridAccess<T>& grid, const float* x, const float* y, const float* z,
                              std::size_t count, float* out);

struct BackendEntry {
  Backend id;
  const char* name;
  /// A marcher for scenes of `kind` at the given batch size (one of kBatchSizes).
  std::unique_ptr<Marcher> (*make_marcher)(int batch_size, MarchKind kind);
  /// The instruction set the backend runs on this CPU.
  std::string (*simd_target)();
  /// Opaque slices: kernels::sample_points over the backend's lane ops.
  SamplePoints<float> sample_points_float;
  SamplePoints<double> sample_points_double;
};

/// nullptr when `backend` is not compiled into this build.
const BackendEntry* find_backend(Backend backend);

// Each compiled backend defines its entry.
const BackendEntry& scalar_backend();
#if defined(VISMO_HAVE_HIGHWAY)
const BackendEntry& highway_backend();
/// The Highway mixed-scene marcher for the best target of this CPU.
std::unique_ptr<Marcher> make_highway_scene_marcher_dispatched(int batch_size);
#endif

/// The fastest ray-queue set-up compiled in (every backend uses it: it
/// agrees bit for bit with setup_row_rays, so the queue is the same).
RowRaySetup row_ray_setup();
/// The fastest batched traversal of the active macro cells compiled in
/// (agrees bit for bit with next_active_runs).
ActiveRunSearch active_run_search();
/// The fastest block-survey rows fold compiled in (agrees with
/// survey_rows_float as SurveyRowsFloat requires).
SurveyRowsFloat rows_survey();
/// The fastest neighbour-difference fold of active_max_difference compiled
/// in (agrees bit for bit with box_differences_float).
BoxDifferencesFloat box_differences();
#if defined(VISMO_HAVE_VE)
const BackendEntry& ve_backend();
#endif

}  // namespace vismo::detail
