// The single-process communicator and the error agreement every
// distributed step goes through.
#include "vismo/communicator.hpp"

#include <exception>
#include <string>

#include "wire.hpp"

namespace vismo {

void SerialCommunicator::start_send(ByteBuffer message, int destination, int tag) {
  if (destination != 0)
    throw InvalidArgument("SerialCommunicator: cannot send to rank " + std::to_string(destination) +
                          " of a one-rank group");
  queued_[tag].push_back(std::move(message));
}

ByteBuffer SerialCommunicator::receive(int source, int tag) {
  auto it = queued_.find(tag);
  if (source != 0 || it == queued_.end() || it->second.empty())
    // Waiting would wait forever: nobody else can send.
    throw Error("SerialCommunicator: no message from rank " + std::to_string(source) + " with tag " +
                std::to_string(tag));
  ByteBuffer message = std::move(it->second.front());
  it->second.pop_front();
  return message;
}

std::vector<ByteBuffer> SerialCommunicator::gather(const ByteBuffer& message, int root) {
  if (root != 0) throw InvalidArgument("SerialCommunicator: root must be 0, got " + std::to_string(root));
  return {message};
}

void SerialCommunicator::broadcast(ByteBuffer& /*message*/, int root) {
  if (root != 0) throw InvalidArgument("SerialCommunicator: root must be 0, got " + std::to_string(root));
}

void SerialCommunicator::allreduce(double* /*values*/, std::size_t /*count*/, ReduceOp /*op*/) {}

std::vector<ByteBuffer> agree_and_gather(Communicator& comm, const std::string& local_error,
                                         const ByteBuffer& payload) {
  detail::ByteWriter w;
  w.put<std::uint8_t>(local_error.empty() ? 0 : 1);
  w.put_string(local_error);
  w.put_vector(payload);
  const std::vector<ByteBuffer> all = comm.allgather(w.take());

  int failing_rank = -1, failing_ranks = 0;
  std::string first_error;
  std::vector<ByteBuffer> payloads;
  payloads.reserve(all.size());
  for (std::size_t r = 0; r < all.size(); ++r) {
    detail::ByteReader in(all[r], "error agreement");
    const bool failed = in.get<std::uint8_t>() != 0;
    std::string error = in.get_string();
    payloads.push_back(in.get_vector<std::byte, ByteBuffer::allocator_type>());
    if (failed) {
      if (failing_rank < 0) {
        failing_rank = static_cast<int>(r);
        first_error = std::move(error);
      }
      ++failing_ranks;
    }
  }
  if (failing_rank >= 0) {
    std::string message = "rank " + std::to_string(failing_rank) + " of " + std::to_string(comm.size()) + ": " +
                          first_error;
    if (failing_ranks > 1)
      message += " (and " + std::to_string(failing_ranks - 1) + " more rank" + (failing_ranks > 2 ? "s" : "") +
                 " failed)";
    throw CollectiveError(message, failing_rank, failing_ranks);
  }
  return payloads;
}

void run_collectively(Communicator& comm, const std::function<void()>& step) {
  std::string error;
  try {
    step();
  } catch (const std::exception& e) {
    error = e.what();
    if (error.empty()) error = "unnamed error";
  } catch (...) {
    error = "an exception that is not a std::exception";
  }
  agree_and_gather(comm, error, {});
}

}  // namespace vismo
