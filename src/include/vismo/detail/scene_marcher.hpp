// The interface through which the renderer drives one backend's mixed-scene
// kernel (volumes, isosurfaces of several fields, translucent slices): one
// marcher per worker thread, holding its batch between queues.
#pragma once

#include <cstddef>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/kernels/march_types.hpp"
#include "vismo/detail/kernels/scene_types.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace vismo::detail {

class SceneMarcher {
 public:
  virtual ~SceneMarcher() = default;
  /// Marches `queue` from `next` on through the block (see march_scene).
  virtual void march(const SceneGrids<float>& grids, const ActiveGrid& active, const SceneParams& params,
                     const RayQueue& queue, std::size_t& next, const PixelSink& sink, bool drain,
                     MarchCounters& counters) = 0;
  virtual void march(const SceneGrids<double>& grids, const ActiveGrid& active, const SceneParams& params,
                     const RayQueue& queue, std::size_t& next, const PixelSink& sink, bool drain,
                     MarchCounters& counters) = 0;
  virtual std::size_t live() const = 0;
  virtual int batch_size() const = 0;
};

}  // namespace vismo::detail
