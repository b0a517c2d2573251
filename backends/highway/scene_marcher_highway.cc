// The Highway mixed-scene marcher (volumes, several fields, translucent
// slices), compiled once per x86 target and dispatched at run time. Its own
// translation unit: it is the largest instantiation of the backend, and the
// two halves then compile in parallel.
#include <memory>

#include "backends/highway/backend_highway.hpp"
#include "vismo/detail/marcher.hpp"

// Re-includes this file once per target in HWY_TARGETS (foreach_target.h).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "backends/highway/scene_marcher_highway.cc"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "backends/highway/kernel_toggle.h"

#include "backends/highway/lane_ops-inl.h"
#include "vismo/detail/kernels/marcher_impl.hpp"
#include "vismo/detail/kernels/volume.hpp"

HWY_BEFORE_NAMESPACE();
namespace vismo::detail {
namespace HWY_NAMESPACE {

std::unique_ptr<Marcher> make_highway_scene_marcher(int batch_size) {
  return make_marcher<HighwayLaneOps, MarchKind::mixed_scene>(batch_size);
}

}  // namespace HWY_NAMESPACE
}  // namespace vismo::detail
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vismo::detail {

HWY_EXPORT(make_highway_scene_marcher);


std::unique_ptr<Marcher> make_highway_scene_marcher_dispatched(int batch_size) {
  return HWY_DYNAMIC_DISPATCH(make_highway_scene_marcher)(batch_size);
}

}  // namespace vismo::detail
#endif  // HWY_ONCE
