// The interface through which the renderer drives one backend's marching
// kernels, for every kind of scene: one marcher per worker thread, holding
// its batch between queues.
#pragma once

#include <cstddef>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

/// Batch sizes (the paper's vector length N): any in [1, kMaxBatchSize].
/// A batch's size is a run-time capacity (RayBatch::capacity) in one of
/// two storages every backend compiles its kernels for: the default's,
/// which every size up to it uses, and the largest. Each storage is
/// another instantiation of every kernel per field type and SIMD target;
/// the default has one of its own so that its lanes' arrays lie no further
/// apart than a batch of 256 needs (docs/architecture.md).
inline constexpr int kDefaultBatchSize = 256;
inline constexpr int kMaxBatchSize = 1024;
inline constexpr std::size_t kBatchStorages[] = {static_cast<std::size_t>(kDefaultBatchSize),
                                                 static_cast<std::size_t>(kMaxBatchSize)};

/// What a scene's rays meet, and so which step and batch a marcher has:
/// isosurfaces of one field only (the isosurface kernel and the plain
/// RayBatch), or anything more (a volume, translucent slices, isosurfaces
/// of several fields: the mixed-scene kernel and its SceneBatch).
enum class MarchKind { isosurfaces, mixed_scene };

/// One block as a marcher draws it: its fields (for isosurfaces only,
/// grids->field[0] is theirs), its active macro cells and what the scene
/// draws (params->iso: the isosurfaces).
template <class T>
struct BlockMarch {
  const SceneGrids<T>* grids = nullptr;
  const ActiveGrid* active = nullptr;
  const SceneParams* params = nullptr;
};

class Marcher {
 public:
  virtual ~Marcher() = default;
  /// Marches `queue` from `next` on through the block (see march_block).
  virtual void march(const BlockMarch<float>& block, const RayQueue& queue, std::size_t& next,
                     const PixelSink& sink, bool drain, MarchCounters& counters) = 0;
  virtual void march(const BlockMarch<double>& block, const RayQueue& queue, std::size_t& next,
                     const PixelSink& sink, bool drain, MarchCounters& counters) = 0;
  /// Live lanes still in the batch.
  virtual std::size_t live() const = 0;
  virtual int batch_size() const = 0;
  virtual MarchKind kind() const = 0;
};

}  // namespace vismo::detail
