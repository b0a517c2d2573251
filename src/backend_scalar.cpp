// The scalar backend: the kernels over ScalarLaneOps, the reference for all others.
#include "backends.hpp"
#include "vismo/detail/kernels/marcher_impl.hpp"
#include "vismo/detail/kernels/volume.hpp"
#include "vismo/detail/kernels/slice.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"

namespace vismo::detail {

const BackendEntry& scalar_backend() {
  static const BackendEntry entry{
      Backend::scalar, "scalar",
      [](int batch_size, MarchKind kind) { return kernels::make_any_marcher<ScalarLaneOps>(batch_size, kind); },
      [] { return std::string("none"); }, kernels::sample_points<ScalarLaneOps, float>,
      kernels::sample_points<ScalarLaneOps, double>};
  return entry;
}

}  // namespace vismo::detail
