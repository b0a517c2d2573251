// How many worker threads a rank uses.
#pragma once

namespace vismo::detail {

/// `requested` if positive, else the number of cores this process may run
/// on (its CPU affinity mask, which MPI launchers and batch systems set).
int resolve_thread_count(int requested);

}  // namespace vismo::detail
