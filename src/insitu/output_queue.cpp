// The output queue and its writer threads.
#include "output_queue.hpp"

#include <exception>

namespace vismo::detail {

OutputQueue::OutputQueue(int threads, int depth, WhenFull when_full)
    : depth_(static_cast<std::size_t>(depth < 1 ? 1 : depth)), when_full_(when_full) {
  for (int t = 0; t < threads; ++t) writers_.emplace_back([this] { writer_loop(); });
}

OutputQueue::~OutputQueue() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    room_or_idle_.wait(lock, [this] { return jobs_.empty() && in_flight_ == 0; });
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (std::thread& t : writers_) t.join();
}

std::uint64_t OutputQueue::bytes_of(const OutputJob& job) {
  const Image& image = job.image;
  const std::uint64_t per_pixel = (4 + 1 + (image.has_normals() ? 3 : 0)) * sizeof(float);
  return per_pixel * image.pixel_count() + job.pixels.bytes.size();
}

void OutputQueue::write(OutputJob& job) {
  std::string failure;
  try {
    if (job.pixels.bytes.empty()) write_image(job.image, job.path, job.options);
    else write_image_bytes(job.pixels, job.path, job.options);
  } catch (const std::exception& e) {
    failure = e.what();
  }
  if (failure.empty()) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = failure;
  else ++later_errors_;
}

void OutputQueue::push(OutputJob job) {
  if (writers_.empty()) {
    write(job);
    return;
  }
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (when_full_ == WhenFull::wait) {
      room_or_idle_.wait(lock, [this] { return jobs_.size() < depth_; });
    } else if (jobs_.size() >= depth_) {
      jobs_.pop_front();
      ++dropped_;
    }
    jobs_.push_back(std::move(job));
  }
  work_ready_.notify_one();
}

void OutputQueue::writer_loop() {
  for (;;) {
    OutputJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
      ++in_flight_;
      in_flight_bytes_ += bytes_of(job);
    }
    room_or_idle_.notify_all();
    write(job);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --in_flight_;
      in_flight_bytes_ -= bytes_of(job);
    }
    room_or_idle_.notify_all();
  }
}

void OutputQueue::wait_until_idle() {
  std::unique_lock<std::mutex> lock(mutex_);
  room_or_idle_.wait(lock, [this] { return jobs_.empty() && in_flight_ == 0; });
}

std::string OutputQueue::take_error() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out = error_;
  if (later_errors_ > 0) out += " (and " + std::to_string(later_errors_) + " more failed writes)";
  error_.clear();
  later_errors_ = 0;
  return out;
}

void OutputQueue::keep_error(const std::string& error) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_.empty()) error_ = error;
  else ++later_errors_;
}

std::uint64_t OutputQueue::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

std::size_t OutputQueue::queued() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return jobs_.size() + static_cast<std::size_t>(in_flight_);
}

std::uint64_t OutputQueue::bytes_held() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::uint64_t bytes = in_flight_bytes_;
  for (const OutputJob& j : jobs_) bytes += bytes_of(j);
  return bytes;
}

}  // namespace vismo::detail
