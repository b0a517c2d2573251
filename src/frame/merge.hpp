// The merge step of a distributed frame: every rank's layer statistics
// gathered into the frame's (the slowest rank's stage times, every rank's
// work summed), after an agreement on whether every layer was drawn.
#pragma once

#include <cstddef>
#include <string>

#include "vismo/communicator.hpp"
#include "vismo/stats.hpp"

namespace vismo::detail {

/// Collective: throws on every rank alike when `error` (this rank's, or
/// empty) is set on any. `local` are this rank's layer statistics (of
/// `blocks` blocks; none: nothing rendered).
RenderStats merge_rank_stats(Communicator& comm, const std::string& error, const RenderStats& local,
                             std::size_t blocks);

}  // namespace vismo::detail
