// IsoMarcher over lane-ops policy O at each compiled batch size (per-target
// header: see kernel_namespace.hpp).
#if defined(VISMO_KERNELS_ISO_MARCHER_IMPL_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_ISO_MARCHER_IMPL_HPP_
#undef VISMO_KERNELS_ISO_MARCHER_IMPL_HPP_
#else
#define VISMO_KERNELS_ISO_MARCHER_IMPL_HPP_
#endif

#include <memory>
#include <string>

#include "vismo/error.hpp"
#include "vismo/detail/iso_marcher.hpp"
#include "vismo/detail/kernels/isosurface.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"

VISMO_KERNEL_BEGIN

template <class O, std::size_t N>
class IsoMarcherOf final : public ::vismo::detail::IsoMarcher {
 public:
  void march(const ::vismo::detail::GridAccess<float>& grid, const ::vismo::detail::ActiveGrid& active,
             const ::vismo::detail::IsoParams& iso,
             const ::vismo::detail::RayQueue& queue, std::size_t& next, const ::vismo::detail::PixelSink& sink, bool drain,
             ::vismo::detail::MarchCounters& counters) override {
    march_isosurfaces<O>(grid, active, iso, queue, next, batch_, sink, drain, counters);
  }
  void march(const ::vismo::detail::GridAccess<double>& grid, const ::vismo::detail::ActiveGrid& active,
             const ::vismo::detail::IsoParams& iso,
             const ::vismo::detail::RayQueue& queue, std::size_t& next, const ::vismo::detail::PixelSink& sink, bool drain,
             ::vismo::detail::MarchCounters& counters) override {
    march_isosurfaces<O>(grid, active, iso, queue, next, batch_, sink, drain, counters);
  }
  std::size_t live() const override { return batch_.size; }
  int batch_size() const override { return static_cast<int>(N); }

 private:
  ::vismo::detail::RayBatch<N> batch_;
};

/// A marcher for `batch_size`, one of ::vismo::detail::kBatchSizes; throws
/// InvalidArgument naming the key otherwise.
template <class O>
std::unique_ptr<::vismo::detail::IsoMarcher> make_iso_marcher(int batch_size) {
  switch (batch_size) {
    case 1: return std::make_unique<IsoMarcherOf<O, 1>>();
    case 3: return std::make_unique<IsoMarcherOf<O, 3>>();
    case 16: return std::make_unique<IsoMarcherOf<O, 16>>();
    case 64: return std::make_unique<IsoMarcherOf<O, 64>>();
    case 255: return std::make_unique<IsoMarcherOf<O, 255>>();
    case 256: return std::make_unique<IsoMarcherOf<O, 256>>();
    case 1024: return std::make_unique<IsoMarcherOf<O, 1024>>();
    default:
      throw ::vismo::InvalidArgument("options.batch_size: " + std::to_string(batch_size) +
                                     " is not one of 1, 3, 16, 64, 255, 256, 1024");
  }
}

VISMO_KERNEL_END

#endif  // per-target include guard
