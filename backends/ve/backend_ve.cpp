// The VE backend: the isosurface kernels over VeLaneOps in plain long loops
// (C++17, for NEC's compiler on SX-Aurora; on x86 whatever g++ makes of them).
#include <memory>
#include <string>

#include "backends/ve/backend_ve.hpp"
#include "backends/ve/lane_ops_ve.hpp"
#include "vismo/detail/kernels/marcher_impl.hpp"
#include "vismo/detail/kernels/volume.hpp"
#include "vismo/detail/kernels/slice.hpp"

namespace vismo::detail {

// The ray queue and the block survey take the portable reference: NEC's
// compiler vectorises their loops, and a backend of its own for them would
// have to agree with it bit for bit anyway.
const BackendOps& ve_backend_ops() {
  static const BackendOps ops{
      Backend::ve,
      "ve",
      [] {
#if defined(__ve__) || defined(__NEC__)
        return std::string("VE");
#else
        return std::string("host auto-vectorisation");
#endif
      },
      &survey_rows_float,
      &box_differences_float,
      &visible_gradient_row_float,
      &visible_normal_turn_row_float,
      &setup_row_rays,
      &setup_lattice_rows,
      &next_active_runs,
      &setup_slice_row,
      kernels::sample_points_checked<ve::VeLaneOps>,
      kernels::sample_points<ve::VeLaneOps, double>,
      [](int batch_size, MarchKind kind) { return kernels::make_any_marcher<ve::VeLaneOps>(batch_size, kind); }};
  return ops;
}

}  // namespace vismo::detail
