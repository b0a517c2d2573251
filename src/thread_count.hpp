// How many worker threads a rank uses, and running work on them.
#pragma once

#include <cstddef>
#include <functional>

namespace vismo::detail {

/// `requested` if positive, else the number of cores this process may run
/// on (its CPU affinity mask, which MPI launchers and batch systems set).
int resolve_thread_count(int requested);

/// Calls work(0) .. work(threads - 1), each on its own thread (work(0) on
/// the caller's), and rethrows the first exception any of them threw. When
/// the system refuses more threads, only the ones that started run: work
/// must take its share dynamically (e.g. from an atomic counter).
void run_workers(int threads, const std::function<void(int)>& work);

/// Calls work(begin, end) over [0, count) in bands of `band` items (the last
/// one shorter), on up to `threads` threads that take the bands in turn.
void run_in_bands(int threads, std::size_t count, std::size_t band,
                  const std::function<void(std::size_t begin, std::size_t end)>& work);

}  // namespace vismo::detail
