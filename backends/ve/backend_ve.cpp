// The VE backend: the isosurface kernels over VeLaneOps in plain long loops
// (C++17, for NEC's compiler on SX-Aurora; on x86 whatever g++ makes of them).
#include <memory>
#include <string>

#include "backends.hpp"
#include "backends/ve/lane_ops_ve.hpp"
#include "vismo/detail/kernels/marcher_impl.hpp"
#include "vismo/detail/kernels/volume.hpp"
#include "vismo/detail/kernels/slice.hpp"

namespace vismo::detail {

const BackendEntry& ve_backend() {
  static const BackendEntry entry{
      Backend::ve, "ve",
      [](int batch_size, MarchKind kind) { return kernels::make_any_marcher<ve::VeLaneOps>(batch_size, kind); },
      [] {
#if defined(__ve__) || defined(__NEC__)
        return std::string("VE");
#else
        return std::string("host auto-vectorisation");
#endif
      },
      kernels::sample_points<ve::VeLaneOps, float>, kernels::sample_points<ve::VeLaneOps, double>};
  return entry;
}

}  // namespace vismo::detail
