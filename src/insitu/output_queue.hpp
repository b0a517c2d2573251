// Writer threads that encode and write images while the simulation runs on,
// fed through a bounded queue.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config.hpp"
#include "vismo/detail/image_bytes.hpp"
#include "vismo/image.hpp"
#include "vismo/image_io.hpp"

namespace vismo::detail {

/// One image to write: its 8-bit pixels for an 8-bit format, else (EXR,
/// which stores float colour and depth) the image itself.
struct OutputJob {
  ImageBytes pixels;
  Image image;
  std::string path;
  ImageWriteOptions options;
};

/// A bounded queue of images and the threads that write them through
/// write_image(). Synchronous (writer_threads 0) writes in push().
/// Thread-safe: push/wait/take_error from the renderer's thread, writes on
/// the writers'.
class OutputQueue {
 public:
  /// `threads` writers (0: write in push), at most `depth` queued images.
  OutputQueue(int threads, int depth, WhenFull when_full);
  /// Waits for every queued image (errors are kept, not thrown).
  ~OutputQueue();
  OutputQueue(const OutputQueue&) = delete;
  OutputQueue& operator=(const OutputQueue&) = delete;

  /// Hands `job` over; when the queue is full waits for room or drops the
  /// oldest queued image, as configured.
  void push(OutputJob job);
  /// Returns once every pushed image is written (or failed).
  void wait_until_idle();
  /// The first write error not yet taken, "" when none; clears it. Later
  /// errors while one is pending are counted in its message.
  std::string take_error();
  /// Keeps `error` as if a write had failed with it (a queue replaced by a
  /// reloaded configuration hands its unreported error on).
  void keep_error(const std::string& error);

  std::uint64_t dropped() const;
  std::size_t queued() const;
  /// Bytes of the queued images and of those being written.
  std::uint64_t bytes_held() const;

 private:
  void writer_loop();
  void write(OutputJob& job);
  static std::uint64_t bytes_of(const OutputJob& job);

  mutable std::mutex mutex_;
  std::condition_variable work_ready_;
  std::condition_variable room_or_idle_;
  std::deque<OutputJob> jobs_;
  int in_flight_ = 0;
  std::uint64_t in_flight_bytes_ = 0;
  std::uint64_t dropped_ = 0;
  std::string error_;
  int later_errors_ = 0;
  bool stopping_ = false;
  std::size_t depth_;
  WhenFull when_full_;
  std::vector<std::thread> writers_;
};

}  // namespace vismo::detail
