// The interface through which the renderer drives one backend's isosurface
// kernel: one marcher per worker thread, holding its batch between queues.
#pragma once

#include <cstddef>
#include <memory>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

/// Batch sizes (the paper's vector length N) that every backend compiles.
inline constexpr int kBatchSizes[] = {1, 3, 16, 64, 255, 256, 1024};
inline constexpr int kDefaultBatchSize = 256;

class IsoMarcher {
 public:
  virtual ~IsoMarcher() = default;
  /// Marches `queue` from `next` on through the block (see march_isosurfaces).
  virtual void march(const GridAccess<float>& grid, const ActiveGrid& active, const IsoParams& iso, const RayQueue& queue,
                     std::size_t& next, const PixelSink& sink, bool drain, MarchCounters& counters) = 0;
  virtual void march(const GridAccess<double>& grid, const ActiveGrid& active, const IsoParams& iso, const RayQueue& queue,
                     std::size_t& next, const PixelSink& sink, bool drain, MarchCounters& counters) = 0;
  /// Live lanes still in the batch.
  virtual std::size_t live() const = 0;
  virtual int batch_size() const = 0;
};

}  // namespace vismo::detail
