// vismo::Communicator over MPI (target vismo::mpi): the only vismo header
// that includes mpi.h, so that the core never needs MPI.
#pragma once

#include <mpi.h>

#include <vector>

#include "vismo/communicator.hpp"

namespace vismo {

/// Runs vismo's messages on a duplicate of an MPI communicator, so they
/// never mix with the simulation's own messages. MPI errors on it come
/// back as vismo::Error naming the call and the peer rank. Collective to
/// construct and to destroy (MPI_Comm_dup / MPI_Comm_free). Called from one
/// thread (MPI_THREAD_FUNNELED suffices). Every wait tests nonblocking
/// requests (MPI-3 collectives, matched probes) and, once the peer is late,
/// yields the core between tests rather than polling it away from the
/// rank's other threads (the next band's render) and the node's other ranks.
class MpiCommunicator final : public Communicator {
 public:
  /// Throws vismo::Error when MPI is not initialised or the dup fails.
  explicit MpiCommunicator(MPI_Comm comm);
  ~MpiCommunicator() override;
  MpiCommunicator(const MpiCommunicator&) = delete;
  MpiCommunicator& operator=(const MpiCommunicator&) = delete;

  /// The duplicated communicator.
  MPI_Comm handle() const { return comm_; }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  void start_send(ByteBuffer message, int destination, int tag) override;
  ByteBuffer receive(int source, int tag) override;
  void finish_sends() override;
  std::vector<ByteBuffer> allgather(const ByteBuffer& message) override;
  std::vector<ByteBuffer> gather(const ByteBuffer& message, int root) override;
  void broadcast(ByteBuffer& message, int root) override;
  void allreduce(double* values, std::size_t count, ReduceOp op) override;
  void barrier() override;

 private:
  struct PendingSend {
    ByteBuffer message;
    MPI_Request request;
  };
  MPI_Comm comm_ = MPI_COMM_NULL;
  int rank_ = 0, size_ = 1;
  std::vector<PendingSend> pending_;
};

/// MPI_Init_thread (funneled) on construction and MPI_Finalize on
/// destruction, for programs that own MPI (apps, tests); does neither when
/// MPI was already initialised by someone else.
class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

 private:
  bool owns_ = false;
};

}  // namespace vismo
