// The scalar backend: the kernels over ScalarLaneOps and the portable ray
// set-up, run search and survey folds, the reference for all others.
#include "backends.hpp"
#include "vismo/detail/kernels/marcher_impl.hpp"
#include "vismo/detail/kernels/volume.hpp"
#include "vismo/detail/kernels/slice.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"

namespace vismo::detail {

const BackendOps& scalar_backend_ops() {
  static const BackendOps ops{
      Backend::scalar,
      "scalar",
      [] { return std::string("none"); },
      &survey_rows_float,
      &box_differences_float,
      &visible_gradient_row_float,
      &visible_normal_turn_row_float,
      &setup_row_rays,
      &setup_lattice_rows,
      &next_active_runs,
      &setup_slice_row,
      kernels::sample_points_checked<ScalarLaneOps>,
      kernels::sample_points<ScalarLaneOps, double>,
      [](int batch_size, MarchKind kind) { return kernels::make_any_marcher<ScalarLaneOps>(batch_size, kind); }};
  return ops;
}

}  // namespace vismo::detail
