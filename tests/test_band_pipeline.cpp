// BandPipeline: the bands come back in order, each the layer its own render
// made, one render at a time, the next one started before a band is handed
// over; a render's failure reaches the caller at its band and starts
// nothing after it; a frame of one band starts no thread.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "frame/band_pipeline.hpp"

namespace {

using vismo::Image;
using vismo::detail::BandPipeline;
using vismo::detail::FrameBand;
using vismo::detail::frame_bands;

// A layer whose first pixel's depth says which band it is (its first row).
Image tagged_layer(const FrameBand& band) {
  Image layer(band.width, band.rows());
  layer.depth()[0] = static_cast<float>(band.y0);
  return layer;
}

TEST(BandPipeline, HandsOverEveryBandInOrderOneRenderAtATime) {
  std::atomic<int> running{0}, most_at_once{0}, rendered{0};
  BandPipeline pipeline(frame_bands(8, 50, 7), [&](const FrameBand& band) {
    const int now = ++running;
    if (now > most_at_once) most_at_once = now;
    // Long enough for the caller to catch up if it did not wait.
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    Image layer = tagged_layer(band);
    --running;
    ++rendered;
    return layer;
  });
  ASSERT_EQ(pipeline.bands().size(), 8u);
  int handed = 0;
  for (const FrameBand& band : pipeline.bands()) {
    const Image layer = pipeline.next();
    ++handed;
    EXPECT_EQ(layer.height(), band.rows());
    EXPECT_EQ(layer.depth()[0], static_cast<float>(band.y0));
    if (handed < 8) {
      // The band after this one is on its way (or done), none beyond it.
      EXPECT_LE(rendered.load(), handed + 1);
    }
  }
  EXPECT_EQ(rendered.load(), 8);
  EXPECT_EQ(most_at_once.load(), 1);
}

TEST(BandPipeline, RendersTheNextBandWhileTheCallerHoldsThisOne) {
  std::atomic<int> rendered{0};
  BandPipeline pipeline(frame_bands(4, 30, 10), [&](const FrameBand& band) {
    ++rendered;
    return tagged_layer(band);
  });
  const Image first = pipeline.next();
  // The caller is busy with band 0; band 1 renders meanwhile.
  for (int i = 0; i < 2000 && rendered.load() < 2; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  EXPECT_EQ(rendered.load(), 2);
  EXPECT_EQ(pipeline.next().depth()[0], 10.0f);
  EXPECT_EQ(pipeline.next().depth()[0], 20.0f);
  EXPECT_EQ(rendered.load(), 3);
}

TEST(BandPipeline, AFailedBandIsRethrownAtItsTurnAndStopsTheRenders) {
  std::atomic<int> rendered{0};
  BandPipeline pipeline(frame_bands(4, 40, 10), [&](const FrameBand& band) {
    ++rendered;
    if (band.y0 == 10) throw std::runtime_error("band at row 10");
    return tagged_layer(band);
  });
  EXPECT_EQ(pipeline.next().depth()[0], 0.0f);
  try {
    pipeline.next();
    FAIL() << "band 1's failure was not rethrown";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "band at row 10");
  }
  EXPECT_EQ(rendered.load(), 2);
}

TEST(BandPipeline, OneBandRendersOnTheCallersThread) {
  const std::thread::id caller = std::this_thread::get_id();
  std::vector<std::thread::id> threads;
  BandPipeline pipeline(frame_bands(4, 30, 0), [&](const FrameBand& band) {
    threads.push_back(std::this_thread::get_id());
    return tagged_layer(band);
  });
  ASSERT_EQ(pipeline.bands().size(), 1u);
  EXPECT_EQ(pipeline.next().height(), 30);
  ASSERT_EQ(threads.size(), 1u);
  EXPECT_EQ(threads[0], caller);
}

}  // namespace
