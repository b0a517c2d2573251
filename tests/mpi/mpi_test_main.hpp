// The main() of a GoogleTest program run under mpirun: MPI for the whole
// run, the world communicator for the tests, and failures of ranks other
// than 0 printed with their rank (gtest's own printer would interleave).
#pragma once

#include <gtest/gtest.h>

#include <iostream>

#include "vismo/mpi/communicator.hpp"

namespace vismo::testing {

class RankFailurePrinter : public ::testing::EmptyTestEventListener {
 public:
  explicit RankFailurePrinter(int r) : rank_(r) {}
  void OnTestPartResult(const ::testing::TestPartResult& result) override {
    if (result.failed())
      std::cerr << "[rank " << rank_ << "] " << (result.file_name() ? result.file_name() : "?") << ":"
                << result.line_number() << ": " << result.summary() << "\n";
  }

 private:
  int rank_;
};

/// Runs every test with `world` pointing at MPI_COMM_WORLD's communicator
/// (null again afterwards); returns RUN_ALL_TESTS()'s status.
inline int run_mpi_tests(int argc, char** argv, MpiCommunicator*& world) {
  MpiSession session(argc, argv);
  int status = 0;
  {
    MpiCommunicator communicator(MPI_COMM_WORLD);
    world = &communicator;
    ::testing::InitGoogleTest(&argc, argv);
    if (communicator.rank() != 0) {
      auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
      delete listeners.Release(listeners.default_result_printer());
      listeners.Append(new RankFailurePrinter(communicator.rank()));
    }
    status = RUN_ALL_TESTS();
    world = nullptr;
  }
  return status;
}

}  // namespace vismo::testing
