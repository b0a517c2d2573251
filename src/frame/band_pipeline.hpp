// A frame's bands rendered one ahead of their use: while the caller
// composites band k over the ranks on its own thread (the thread that makes
// the MPI calls, as MPI_THREAD_FUNNELED asks), a helper thread renders band
// k + 1, so that a rank done with its share of a band renders the next
// instead of waiting for the slower rank. At most two band layers are
// alive; a frame of one band starts no thread. One process has no such
// waits to fill and renders its bands in turn (render_layer).
#pragma once

#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

#include "vismo/detail/frame_band.hpp"
#include "vismo/image.hpp"

namespace vismo::detail {

class BandPipeline {
 public:
  /// The layer of a band; called for each band in order, never two at once.
  using RenderBand = std::function<Image(const FrameBand& band)>;

  BandPipeline(std::vector<FrameBand> bands, RenderBand render);
  /// Waits for a band still being rendered (its result is dropped).
  ~BandPipeline();
  BandPipeline(const BandPipeline&) = delete;
  BandPipeline& operator=(const BandPipeline&) = delete;

  const std::vector<FrameBand>& bands() const { return bands_; }

  /// The layer of the next band, top to bottom (the first is rendered on the
  /// caller's thread); the render of the band after it has started when
  /// this returns. Rethrows what the band's render threw, and then starts
  /// nothing more.
  Image next();

 private:
  void start_ahead();

  std::vector<FrameBand> bands_;
  RenderBand render_;
  std::size_t next_ = 0;
  std::thread helper_;  // renders bands_[next_] into ahead_ while joinable
  Image ahead_;
  std::exception_ptr ahead_failure_;
};

}  // namespace vismo::detail
