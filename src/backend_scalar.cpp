// The scalar backend: the kernels over ScalarLaneOps, the reference for all others.
#include "backends.hpp"
#include "vismo/detail/kernels/iso_marcher_impl.hpp"
#include "vismo/detail/kernels/scene_marcher_impl.hpp"
#include "vismo/detail/kernels/slice.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"

namespace vismo::detail {

const BackendEntry& scalar_backend() {
  static const BackendEntry entry{
      Backend::scalar, "scalar",
      [](int batch_size) { return kernels::make_iso_marcher<ScalarLaneOps>(batch_size); },
      [] { return std::string("none"); }, kernels::sample_points<ScalarLaneOps, float>,
      kernels::sample_points<ScalarLaneOps, double>,
      [](int batch_size) { return kernels::make_scene_marcher<ScalarLaneOps>(batch_size); }};
  return entry;
}

}  // namespace vismo::detail
