// The helper thread of BandPipeline: one per band after the first, started
// when the band before it is handed over and joined when it is asked for.
#include "frame/band_pipeline.hpp"

#include <system_error>
#include <utility>

namespace vismo::detail {

BandPipeline::BandPipeline(std::vector<FrameBand> bands, RenderBand render)
    : bands_(std::move(bands)), render_(std::move(render)) {}

BandPipeline::~BandPipeline() {
  if (helper_.joinable()) helper_.join();
}

Image BandPipeline::next() {
  Image layer;
  if (helper_.joinable()) {
    helper_.join();
    if (ahead_failure_) {
      next_ = bands_.size();
      std::rethrow_exception(std::exchange(ahead_failure_, nullptr));
    }
    layer = std::move(ahead_);
  } else {
    layer = render_(bands_[next_]);
  }
  ++next_;
  if (next_ < bands_.size()) start_ahead();
  return layer;
}

void BandPipeline::start_ahead() {
  try {
    helper_ = std::thread([this, band = bands_[next_]] {
      try {
        ahead_ = render_(band);
      } catch (...) {
        ahead_failure_ = std::current_exception();
      }
    });
  } catch (const std::system_error&) {
    // No thread to be had (a process or cgroup limit): next() renders the
    // band itself, as without the pipeline.
  }
}

}  // namespace vismo::detail
