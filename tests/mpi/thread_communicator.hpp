// An in-process vismo::Communicator of N threads, so that every compositing
// strategy can be tested at any rank count without MPI (and under ASan
// without OpenMPI's leaks).
#pragma once

#include <algorithm>
#include <barrier>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "vismo/communicator.hpp"

namespace vismo::testing {

class ThreadGroup {
 public:
  explicit ThreadGroup(int size) : size_(size), slots_(static_cast<std::size_t>(size)), barrier_(size) {}

  /// Runs fn(comm) on `size` threads, one rank each; rethrows the first
  /// exception (a rank that throws before a collective the others are in
  /// would hang them: test only paths where every rank reaches the same
  /// collectives, or where all throw alike).
  void run(const std::function<void(Communicator&)>& fn) {
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(size_));
    std::vector<std::thread> threads;
    for (int r = 0; r < size_; ++r)
      threads.emplace_back([&, r] {
        Rank comm(*this, r);
        try {
          fn(comm);
        } catch (...) {
          errors[static_cast<std::size_t>(r)] = std::current_exception();
        }
      });
    for (auto& t : threads) t.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

 private:
  class Rank final : public Communicator {
   public:
    Rank(ThreadGroup& group, int rank) : g_(group), rank_(rank) {}
    int rank() const override { return rank_; }
    int size() const override { return g_.size_; }
    void start_send(ByteBuffer message, int destination, int tag) override {
      {
        std::lock_guard<std::mutex> lock(g_.mutex_);
        g_.mail_[{rank_, destination, tag}].push_back(std::move(message));
      }
      g_.arrived_.notify_all();
    }
    ByteBuffer receive(int source, int tag) override {
      std::unique_lock<std::mutex> lock(g_.mutex_);
      auto& box = g_.mail_[{source, rank_, tag}];
      g_.arrived_.wait(lock, [&] { return !box.empty(); });
      ByteBuffer m = std::move(box.front());
      box.pop_front();
      return m;
    }
    void finish_sends() override {}
    std::vector<ByteBuffer> allgather(const ByteBuffer& message) override {
      g_.slots_[static_cast<std::size_t>(rank_)] = message;
      g_.barrier_.arrive_and_wait();
      std::vector<ByteBuffer> all = g_.slots_;
      g_.barrier_.arrive_and_wait();
      return all;
    }
    std::vector<ByteBuffer> gather(const ByteBuffer& message, int root) override {
      std::vector<ByteBuffer> all = allgather(message);
      if (rank_ != root) all.clear();
      return all;
    }
    void broadcast(ByteBuffer& message, int root) override { message = allgather(message)[static_cast<std::size_t>(root)]; }
    void allreduce(double* values, std::size_t count, ReduceOp op) override {
      ByteBuffer mine(count * sizeof(double));
      std::memcpy(mine.data(), values, mine.size());
      const std::vector<ByteBuffer> all = allgather(mine);
      for (std::size_t i = 0; i < count; ++i) {
        double acc = 0;
        for (std::size_t r = 0; r < all.size(); ++r) {
          double v;
          std::memcpy(&v, all[r].data() + i * sizeof(double), sizeof v);
          if (r == 0) acc = v;
          else if (op == ReduceOp::sum) acc += v;
          else if (op == ReduceOp::min) acc = std::min(acc, v);
          else acc = std::max(acc, v);
        }
        values[i] = acc;
      }
    }
    void barrier() override { g_.barrier_.arrive_and_wait(); }

   private:
    ThreadGroup& g_;
    int rank_;
  };

  int size_;
  std::mutex mutex_;
  std::condition_variable arrived_;
  std::map<std::tuple<int, int, int>, std::deque<ByteBuffer>> mail_;
  std::vector<ByteBuffer> slots_;
  std::barrier<> barrier_;
};

}  // namespace vismo::testing
