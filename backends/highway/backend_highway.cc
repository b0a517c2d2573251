// The Highway backend: the isosurface and slice kernels over HighwayLaneOps,
// compiled once per x86 target and dispatched at run time to the best one
// this CPU has (the mixed-scene marcher: scene_marcher_highway.cc).
#include <memory>
#include <string>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/marcher.hpp"

// Re-includes this file once per target in HWY_TARGETS (foreach_target.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/backend_highway.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "backends/highway/kernel_toggle.h"

#include "backends/highway/lane_ops-inl.h"
#include "vismo/detail/kernels/isosurface.hpp"
#include "vismo/detail/kernels/marcher_impl.hpp"
#include "vismo/detail/kernels/slice.hpp"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

std::unique_ptr<Marcher> make_highway_iso_marcher(int batch_size) {
  return make_marcher<HighwayLaneOps, MarchKind::isosurfaces>(batch_size);
}

const char* highway_target_name() { return hwy::TargetName(HWY_TARGET); }

// HWY_EXPORT takes named non-template functions (Highway 1.0.3).
bool highway_sample_points_float(const GridAccess<float>& grid, const float* x, const float* y, const float* z,
                                 std::size_t count, float largest, float* out) {
  return sample_points_checked<HighwayLaneOps>(grid, x, y, z, count, largest, out);
}
void highway_sample_points_double(const GridAccess<double>& grid, const float* x, const float* y, const float* z,
                                  std::size_t count, float* out) {
  sample_points<HighwayLaneOps>(grid, x, y, z, count, out);
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(make_highway_iso_marcher);
HWY_EXPORT(highway_target_name);
HWY_EXPORT(highway_sample_points_float);
HWY_EXPORT(highway_sample_points_double);


const BackendOps& highway_backend_ops() {
  // Dispatch on every call, not once: tests switch targets in between
  // (hwy::SetSupportedTargetsForTest) and the cost is one indirect call.
  static const BackendOps ops{
      Backend::highway,
      "highway",
      [] { return std::string(HWY_DYNAMIC_DISPATCH(highway_target_name)()); },
      highway_survey_rows(),
      highway_box_differences(),
      highway_visible_gradient_row(),
      highway_visible_normal_turn_row(),
      highway_row_ray_setup(),
      highway_lattice_row_setup(),
      highway_active_run_search(),
      highway_slice_row_setup(),
      [](const GridAccess<float>& grid, const float* x, const float* y, const float* z, std::size_t count,
         float largest, float* out) {
        return HWY_DYNAMIC_DISPATCH(highway_sample_points_float)(grid, x, y, z, count, largest, out);
      },
      [](const GridAccess<double>& grid, const float* x, const float* y, const float* z, std::size_t count,
         float* out) { HWY_DYNAMIC_DISPATCH(highway_sample_points_double)(grid, x, y, z, count, out); },
      [](int batch_size, MarchKind kind) {
        return kind == MarchKind::mixed_scene ? make_highway_scene_marcher_dispatched(batch_size)
                                              : HWY_DYNAMIC_DISPATCH(make_highway_iso_marcher)(batch_size);
      }};
  return ops;
}

}  // namespace vismo::detail
#endif  // HWY_ONCE
