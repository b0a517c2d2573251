// Marcher over lane-ops policy O in each batch storage, for either
// kind of scene (per-target header: see kernel_namespace.hpp). Include the
// kernel header of each kind instantiated (isosurface.hpp, volume.hpp)
// before instantiating it.
#if defined(VISMO_KERNELS_MARCHER_IMPL_HPP_) == defined(VISMO_TARGET_TOGGLE)
#ifdef VISMO_KERNELS_MARCHER_IMPL_HPP_
#undef VISMO_KERNELS_MARCHER_IMPL_HPP_
#else
#define VISMO_KERNELS_MARCHER_IMPL_HPP_
#endif

#include <cstddef>
#include <iterator>
#include <memory>
#include <string>

#include "vismo/error.hpp"
#include "vismo/detail/kernels/kernel_namespace.hpp"
#include "vismo/detail/kernels/march_loop.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/detail/ray_batch.hpp"
#include "vismo/detail/scene_batch.hpp"

VISMO_KERNEL_BEGIN

// The steps of each kind (kernels/isosurface.hpp, kernels/volume.hpp): a
// translation unit includes the kernels of the kinds it instantiates.
template <class O, class T, std::size_t N>
class IsoSteps;
template <class O, class T, std::size_t N>
class SceneSteps;

/// The batch and step of a kind of scene, in batch storage N.
template <class O, ::vismo::detail::MarchKind kKind, std::size_t N>
struct MarchOf;

template <class O, std::size_t N>
struct MarchOf<O, ::vismo::detail::MarchKind::isosurfaces, N> {
  using Batch = ::vismo::detail::RayBatch<N>;
  template <class T>
  static IsoSteps<O, T, N> steps(const ::vismo::detail::BlockMarch<T>& block, const ::vismo::detail::PixelSink& sink) {
    return {block.grids->field[0], *block.active, block.params->iso, sink};
  }
};

template <class O, std::size_t N>
struct MarchOf<O, ::vismo::detail::MarchKind::mixed_scene, N> {
  using Batch = ::vismo::detail::SceneBatch<N>;
  template <class T>
  static SceneSteps<O, T, N> steps(const ::vismo::detail::BlockMarch<T>& block, const ::vismo::detail::PixelSink& sink) {
    return {*block.grids, *block.active, *block.params, sink};
  }
};

/// The marcher of one kind and storage N, whose batch holds `batch_size`
/// rays (at most N).
template <class O, ::vismo::detail::MarchKind kKind, std::size_t N>
class MarcherOf final : public ::vismo::detail::Marcher {
 public:
  explicit MarcherOf(int batch_size) { batch_.capacity = static_cast<std::size_t>(batch_size); }
  void march(const ::vismo::detail::BlockMarch<float>& block, const ::vismo::detail::RayQueue& queue, std::size_t& next,
             const ::vismo::detail::PixelSink& sink, bool drain, ::vismo::detail::MarchCounters& counters) override {
    auto steps = Kind::steps(block, sink);
    march_block<O>(steps, queue, next, batch_, drain, counters);
  }
  void march(const ::vismo::detail::BlockMarch<double>& block, const ::vismo::detail::RayQueue& queue, std::size_t& next,
             const ::vismo::detail::PixelSink& sink, bool drain, ::vismo::detail::MarchCounters& counters) override {
    auto steps = Kind::steps(block, sink);
    march_block<O>(steps, queue, next, batch_, drain, counters);
  }
  std::size_t live() const override { return batch_.size; }
  int batch_size() const override { return static_cast<int>(batch_.capacity); }
  ::vismo::detail::MarchKind kind() const override { return kKind; }

 private:
  using Kind = MarchOf<O, kKind, N>;
  typename Kind::Batch batch_;
};

/// A marcher of `kKind` for `batch_size` rays, in [1, kMaxBatchSize], in
/// the smallest of kBatchStorages that holds them; throws InvalidArgument
/// naming the key otherwise.
template <class O, ::vismo::detail::MarchKind kKind>
std::unique_ptr<::vismo::detail::Marcher> make_marcher(int batch_size) {
  using ::vismo::detail::kBatchStorages;
  if (batch_size < 1 || batch_size > ::vismo::detail::kMaxBatchSize)
    throw ::vismo::InvalidArgument("options.batch_size: " + std::to_string(batch_size) + " is not in [1, " +
                                   std::to_string(::vismo::detail::kMaxBatchSize) + "]");
  static_assert(std::size(kBatchStorages) == 2 && kBatchStorages[1] == ::vismo::detail::kMaxBatchSize);
  if (static_cast<std::size_t>(batch_size) <= kBatchStorages[0])
    return std::make_unique<MarcherOf<O, kKind, kBatchStorages[0]>>(batch_size);
  return std::make_unique<MarcherOf<O, kKind, kBatchStorages[1]>>(batch_size);
}

/// make_marcher for a kind chosen at run time.
template <class O>
std::unique_ptr<::vismo::detail::Marcher> make_any_marcher(int batch_size, ::vismo::detail::MarchKind kind) {
  return kind == ::vismo::detail::MarchKind::mixed_scene ? make_marcher<O, ::vismo::detail::MarchKind::mixed_scene>(batch_size)
                                                 : make_marcher<O, ::vismo::detail::MarchKind::isosurfaces>(batch_size);
}

VISMO_KERNEL_END

#endif  // per-target include guard
