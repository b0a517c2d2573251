// The MPI implementation of vismo::Communicator: non-blocking sends kept
// until finish_sends(), matched probes for messages of unknown size, and
// size-then-data collectives for the byte gathers. Every wait is a loop of
// tests that yields the core between tests once the peer is late
// (yielding_wait), so that a rank waiting at a band's composite leaves the
// core to its own thread rendering the next band and to the other ranks on
// the node.
#include "vismo/mpi/communicator.hpp"

#include <chrono>
#include <climits>
#include <string>
#include <thread>

namespace vismo {
namespace {

void check(int code, const char* call, int peer = -1) {
  if (code == MPI_SUCCESS) return;
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  std::string message = std::string(call) + " failed";
  if (peer >= 0) message += " (peer rank " + std::to_string(peer) + ")";
  throw Error(message + ": " + std::string(text, static_cast<std::size_t>(length)));
}

int as_count(std::size_t bytes, const char* what) {
  if (bytes > static_cast<std::size_t>(INT_MAX))
    throw Error(std::string(what) + ": message of " + std::to_string(bytes) +
                " bytes exceeds MPI's int count (2^31 - 1 bytes)");
  return static_cast<int>(bytes);
}

// Sizes of every rank's message and their displacements in one buffer.
struct Layout {
  std::vector<int> counts, displacements;
  std::size_t total = 0;
};

Layout layout_of(const std::vector<int>& counts) {
  Layout l;
  l.counts = counts;
  for (int c : counts) {
    l.displacements.push_back(as_count(l.total, "gather"));
    l.total += static_cast<std::size_t>(c);
  }
  as_count(l.total, "gather");
  return l;
}

std::vector<ByteBuffer> split(const ByteBuffer& all, const Layout& l) {
  std::vector<ByteBuffer> out(l.counts.size());
  for (std::size_t r = 0; r < out.size(); ++r) {
    const auto begin = all.begin() + l.displacements[r];
    out[r].assign(begin, begin + l.counts[r]);
  }
  return out;
}

// Calls `test` until it says done: in a tight loop for the first 50 us (the
// usual exchange of a composite, where the peer is ready), then yielding the
// core between tests. MPI's own waits poll without yielding until the peer
// comes, which on a node with fewer cores than threads (a rank bound to one
// core, its render on a helper thread) takes the core from the render.
// Sleeping between tests instead was slower (1.4x the whole image's time
// at 64-row bands, against 1.13-1.19x): the waits are short, and a woken
// thread comes back late.
template <class Test>
void wait_until(Test test) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  while (!test())
    if (Clock::now() - start > std::chrono::microseconds(50)) std::this_thread::yield();
}

void yielding_wait(int count, MPI_Request* requests, const char* call, int peer = -1) {
  wait_until([&] {
    int done = 0;
    check(MPI_Testall(count, requests, &done, MPI_STATUSES_IGNORE), call, peer);
    return done != 0;
  });
}

void yielding_wait(MPI_Request& request, const char* call, int peer = -1) { yielding_wait(1, &request, call, peer); }

}  // namespace

MpiCommunicator::MpiCommunicator(MPI_Comm comm) {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  if (!initialized || finalized) throw Error("MpiCommunicator: MPI is not initialised (or already finalised)");
  check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  // Errors come back as codes that become vismo::Error, not an abort.
  MPI_Comm_set_errhandler(comm_, MPI_ERRORS_RETURN);
  check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
  check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
}

MpiCommunicator::~MpiCommunicator() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized) return;
  for (PendingSend& p : pending_) MPI_Wait(&p.request, MPI_STATUS_IGNORE);
  MPI_Comm_free(&comm_);
}

void MpiCommunicator::start_send(ByteBuffer message, int destination, int tag) {
  pending_.push_back(PendingSend{std::move(message), MPI_REQUEST_NULL});
  PendingSend& p = pending_.back();
  check(MPI_Isend(p.message.data(), as_count(p.message.size(), "MPI_Isend"), MPI_BYTE, destination, tag, comm_,
                  &p.request),
        "MPI_Isend", destination);
}

ByteBuffer MpiCommunicator::receive(int source, int tag) {
  MPI_Message handle;
  MPI_Status status;
  wait_until([&] {
    int found = 0;
    check(MPI_Improbe(source, tag, comm_, &found, &handle, &status), "MPI_Improbe", source);
    return found != 0;
  });
  int count = 0;
  check(MPI_Get_count(&status, MPI_BYTE, &count), "MPI_Get_count", source);
  ByteBuffer message(static_cast<std::size_t>(count));
  check(MPI_Mrecv(message.data(), count, MPI_BYTE, &handle, MPI_STATUS_IGNORE), "MPI_Mrecv", source);
  return message;
}

void MpiCommunicator::finish_sends() {
  std::vector<MPI_Request> requests;
  requests.reserve(pending_.size());
  for (PendingSend& p : pending_) requests.push_back(p.request);
  struct Clear {
    std::vector<PendingSend>& pending;
    ~Clear() { pending.clear(); }
  } clear{pending_};
  yielding_wait(static_cast<int>(requests.size()), requests.data(), "MPI_Waitall");
}

std::vector<ByteBuffer> MpiCommunicator::allgather(const ByteBuffer& message) {
  int mine = as_count(message.size(), "MPI_Allgather");
  std::vector<int> counts(static_cast<std::size_t>(size_));
  MPI_Request request;
  check(MPI_Iallgather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, comm_, &request), "MPI_Iallgather");
  yielding_wait(request, "MPI_Iallgather");
  const Layout l = layout_of(counts);
  ByteBuffer all(l.total);
  check(MPI_Iallgatherv(message.data(), mine, MPI_BYTE, all.data(), l.counts.data(), l.displacements.data(),
                        MPI_BYTE, comm_, &request),
        "MPI_Iallgatherv");
  yielding_wait(request, "MPI_Iallgatherv");
  return split(all, l);
}

std::vector<ByteBuffer> MpiCommunicator::gather(const ByteBuffer& message, int root) {
  int mine = as_count(message.size(), "MPI_Gather");
  std::vector<int> counts(rank_ == root ? static_cast<std::size_t>(size_) : 0);
  MPI_Request request;
  check(MPI_Igather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm_, &request), "MPI_Igather", root);
  yielding_wait(request, "MPI_Igather", root);
  if (rank_ != root) {
    check(MPI_Igatherv(message.data(), mine, MPI_BYTE, nullptr, nullptr, nullptr, MPI_BYTE, root, comm_, &request),
          "MPI_Igatherv", root);
    yielding_wait(request, "MPI_Igatherv", root);
    return {};
  }
  const Layout l = layout_of(counts);
  ByteBuffer all(l.total);
  check(MPI_Igatherv(message.data(), mine, MPI_BYTE, all.data(), l.counts.data(), l.displacements.data(), MPI_BYTE,
                     root, comm_, &request),
        "MPI_Igatherv", root);
  yielding_wait(request, "MPI_Igatherv", root);
  return split(all, l);
}

void MpiCommunicator::broadcast(ByteBuffer& message, int root) {
  unsigned long long size = message.size();
  MPI_Request request;
  check(MPI_Ibcast(&size, 1, MPI_UNSIGNED_LONG_LONG, root, comm_, &request), "MPI_Ibcast", root);
  yielding_wait(request, "MPI_Ibcast", root);
  message.resize(static_cast<std::size_t>(size));
  check(MPI_Ibcast(message.data(), as_count(message.size(), "MPI_Ibcast"), MPI_BYTE, root, comm_, &request),
        "MPI_Ibcast", root);
  yielding_wait(request, "MPI_Ibcast", root);
}

void MpiCommunicator::allreduce(double* values, std::size_t count, ReduceOp op) {
  const MPI_Op mpi_op = op == ReduceOp::sum ? MPI_SUM : (op == ReduceOp::min ? MPI_MIN : MPI_MAX);
  MPI_Request request;
  check(MPI_Iallreduce(MPI_IN_PLACE, values, as_count(count, "MPI_Iallreduce"), MPI_DOUBLE, mpi_op, comm_, &request),
        "MPI_Iallreduce");
  yielding_wait(request, "MPI_Iallreduce");
}

void MpiCommunicator::barrier() {
  MPI_Request request;
  check(MPI_Ibarrier(comm_, &request), "MPI_Ibarrier");
  yielding_wait(request, "MPI_Ibarrier");
}

MpiSession::MpiSession(int& argc, char**& argv) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) return;
  int provided = 0;
  check(MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
  owns_ = true;
}

MpiSession::~MpiSession() {
  if (!owns_) return;
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) MPI_Finalize();
}

}  // namespace vismo
