// Marcher over lane-ops policy O at each compiled batch size, for either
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
#include <type_traits>
#include <utility>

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

/// The batch and step of a kind of scene, at batch size N.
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

template <class O, ::vismo::detail::MarchKind kKind, std::size_t N>
class MarcherOf final : public ::vismo::detail::Marcher {
 public:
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
  int batch_size() const override { return static_cast<int>(N); }
  ::vismo::detail::MarchKind kind() const override { return kKind; }

 private:
  using Kind = MarchOf<O, kKind, N>;
  typename Kind::Batch batch_;
};

/// The marcher of kBatchSizes[I] that equals `batch_size`; null if none does.
template <class O, ::vismo::detail::MarchKind kKind, std::size_t... I>
std::unique_ptr<::vismo::detail::Marcher> marcher_of_size(int batch_size, std::index_sequence<I...>) {
  std::unique_ptr<::vismo::detail::Marcher> marcher;
  ((batch_size == ::vismo::detail::kBatchSizes[I] &&
    (marcher = std::make_unique<MarcherOf<O, kKind, static_cast<std::size_t>(::vismo::detail::kBatchSizes[I])>>(), true)) ||
   ...);
  return marcher;
}

/// A marcher of `kKind` for `batch_size`, one of ::vismo::detail::kBatchSizes;
/// throws InvalidArgument naming the key otherwise.
template <class O, ::vismo::detail::MarchKind kKind>
std::unique_ptr<::vismo::detail::Marcher> make_marcher(int batch_size) {
  std::unique_ptr<::vismo::detail::Marcher> marcher =
      marcher_of_size<O, kKind>(batch_size, std::make_index_sequence<std::size(::vismo::detail::kBatchSizes)>{});
  if (marcher == nullptr)
    throw ::vismo::InvalidArgument("options.batch_size: " + std::to_string(batch_size) + " is not one of " +
                                   ::vismo::detail::batch_size_list());
  return marcher;
}

/// make_marcher for a kind chosen at run time.
template <class O>
std::unique_ptr<::vismo::detail::Marcher> make_any_marcher(int batch_size, ::vismo::detail::MarchKind kind) {
  return kind == ::vismo::detail::MarchKind::mixed_scene ? make_marcher<O, ::vismo::detail::MarchKind::mixed_scene>(batch_size)
                                                 : make_marcher<O, ::vismo::detail::MarchKind::isosurfaces>(batch_size);
}

VISMO_KERNEL_END

#endif  // per-target include guard
