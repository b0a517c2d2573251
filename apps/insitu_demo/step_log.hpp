// What the demo prints: per step, the step's wall time and how long
// vismo's publish kept the simulation (the slowest rank's of each), and
// the totals at the end. Rank 0 prints; every rank must call record().
#pragma once

#include <mpi.h>

#include <cstdint>
#include <cstdio>

#include "vismo/renderer.hpp"

namespace insitu_demo {

class StepLog {
 public:
  explicit StepLog(MPI_Comm comm);

  /// Collective. `report` is null on steps that published nothing.
  void record(std::int64_t step, double time, double simulation_seconds, const vismo::PublishReport* report);
  /// Rank 0 prints the totals; `close_seconds` is how long close() waited
  /// for the writers.
  void print_summary(double close_seconds) const;

 private:
  MPI_Comm comm_;
  int rank_ = 0;
  std::int64_t steps_ = 0, publishes_ = 0, images_ = 0;
  double simulation_seconds_ = 0, blocking_seconds_ = 0, render_seconds_ = 0;
};

}  // namespace insitu_demo
