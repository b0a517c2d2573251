#include "step_log.hpp"

namespace insitu_demo {

StepLog::StepLog(MPI_Comm comm) : comm_(comm) { MPI_Comm_rank(comm, &rank_); }

void StepLog::record(std::int64_t step, double time, double simulation_seconds, const vismo::PublishReport* report) {
  // The slowest rank's times: the step is as long as its longest part.
  double local[3] = {simulation_seconds, report ? report->blocking_seconds : 0.0, 0.0};
  if (report)
    for (const vismo::PublishedImage& image : report->images) local[2] += image.stats.total;
  double slowest[3] = {0, 0, 0};
  MPI_Reduce(local, slowest, 3, MPI_DOUBLE, MPI_MAX, 0, comm_);
  if (step > 0) {
    ++steps_;
    simulation_seconds_ += slowest[0];
  }
  if (report) {
    ++publishes_;
    images_ += static_cast<std::int64_t>(report->images.size());
    blocking_seconds_ += slowest[1];
    render_seconds_ += slowest[2];
  }
  if (rank_ != 0) return;
  std::printf("step %5lld  t %8.4f  simulation %8.2f ms  vismo %8.2f ms", static_cast<long long>(step), time,
              1e3 * slowest[0], 1e3 * slowest[1]);
  if (report) std::printf("  (%zu images, %zu queued)", report->images.size(), report->queued_images);
  std::printf("\n");
  std::fflush(stdout);
}

void StepLog::print_summary(double close_seconds) const {
  if (rank_ != 0) return;
  const double per_step = steps_ ? simulation_seconds_ / static_cast<double>(steps_) : 0.0;
  const double per_publish = publishes_ ? blocking_seconds_ / static_cast<double>(publishes_) : 0.0;
  const double per_image = images_ ? blocking_seconds_ / static_cast<double>(images_) : 0.0;
  std::printf("simulation: %lld steps, %.3f s, %.2f ms per step\n", static_cast<long long>(steps_), simulation_seconds_,
              1e3 * per_step);
  std::printf("vismo: %lld publishes, %lld images, publish blocked %.3f s (%.1f ms per publish, %.1f ms per image; "
              "rendering %.3f s of it), close waited %.1f ms\n",
              static_cast<long long>(publishes_), static_cast<long long>(images_), blocking_seconds_,
              1e3 * per_publish, 1e3 * per_image, render_seconds_, 1e3 * close_seconds);
}

}  // namespace insitu_demo
