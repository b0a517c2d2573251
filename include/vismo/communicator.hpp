// The message passing that distributed rendering runs on, free of MPI (as
// IceT's IceTCommunicator): MPI, one process, or any other transport.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "vismo/detail/block_cache.hpp"
#include "vismo/error.hpp"

namespace vismo {

/// An untyped message. Senders serialise with memcpy; every rank of a run
/// has the same endianness and type sizes. Image-sized messages reuse
/// blocks of earlier frames (detail::CachedAllocator): faulting in fresh
/// pages cost more than compositing on the machines measured.
using ByteBuffer = std::vector<std::byte, detail::CachedAllocator<std::byte>>;

enum class ReduceOp { sum, min, max };

/// A group of ranks that exchange messages. Every collective (allgather,
/// gather, broadcast, allreduce, barrier) must be entered by every rank in
/// the same order. Implementations throw vismo::Error when the transport
/// fails. vismo::MpiCommunicator (target vismo::mpi) wraps an MPI_Comm.
class Communicator {
 public:
  virtual ~Communicator() = default;

  virtual int rank() const = 0;
  virtual int size() const = 0;

  /// Starts sending `message` to rank `destination` and returns at once; the
  /// communicator keeps the buffer until finish_sends(). Messages between
  /// one pair of ranks with one tag arrive in the order they were sent.
  virtual void start_send(ByteBuffer message, int destination, int tag) = 0;
  /// Blocks until the next message from rank `source` with `tag` arrives,
  /// whatever its size.
  virtual ByteBuffer receive(int source, int tag) = 0;
  /// Blocks until every message started on this rank has been sent.
  virtual void finish_sends() = 0;

  /// Every rank's `message`, indexed by rank, on every rank.
  virtual std::vector<ByteBuffer> allgather(const ByteBuffer& message) = 0;
  /// Every rank's `message`, indexed by rank, on `root`; empty elsewhere.
  virtual std::vector<ByteBuffer> gather(const ByteBuffer& message, int root) = 0;
  /// `message` of `root` replaces `message` on every other rank.
  virtual void broadcast(ByteBuffer& message, int root) = 0;
  /// Element-wise reduction of `count` values across ranks, result on every rank.
  virtual void allreduce(double* values, std::size_t count, ReduceOp op) = 0;
  virtual void barrier() = 0;
};

/// The communicator of a single process (rank 0 of 1): messages to itself
/// are queued. Lets render_distributed() run without MPI.
class SerialCommunicator final : public Communicator {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  void start_send(ByteBuffer message, int destination, int tag) override;
  ByteBuffer receive(int source, int tag) override;
  void finish_sends() override {}
  std::vector<ByteBuffer> allgather(const ByteBuffer& message) override { return {message}; }
  std::vector<ByteBuffer> gather(const ByteBuffer& message, int root) override;
  void broadcast(ByteBuffer& message, int root) override;
  void allreduce(double* values, std::size_t count, ReduceOp op) override;
  void barrier() override {}

 private:
  std::map<int, std::deque<ByteBuffer>> queued_;  // by tag
};

/// What every rank throws when a step failed on one or more ranks: the same
/// message everywhere, "rank R of N: <what failed there>", naming the lowest
/// failing rank (and how many others failed).
class CollectiveError : public Error {
 public:
  CollectiveError(const std::string& message, int failing_rank, int failing_ranks)
      : Error(message), failing_rank_(failing_rank), failing_ranks_(failing_ranks) {}
  /// The lowest rank on which the step threw.
  int failing_rank() const { return failing_rank_; }
  /// How many ranks threw.
  int failing_ranks() const { return failing_ranks_; }

 private:
  int failing_rank_;
  int failing_ranks_;
};

/// Runs `step` on this rank, then agrees with every other rank (one
/// allgather): if `step` threw on any rank (any std::exception), every rank
/// throws the same CollectiveError; otherwise every rank returns. Use it
/// around per-rank set-up (building FieldViews, reading input) so that a bad
/// input on one rank cannot leave the others waiting in a later collective.
void run_collectively(Communicator& comm, const std::function<void()>& step);

/// The lower-level agreement behind run_collectively(): every rank passes
/// its error message (empty when it succeeded) and a payload; returns every
/// rank's payload, or throws the CollectiveError on every rank when any
/// error message is non-empty.
std::vector<ByteBuffer> agree_and_gather(Communicator& comm, const std::string& local_error,
                                         const ByteBuffer& payload);

}  // namespace vismo
