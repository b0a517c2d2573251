// Ghost layers a block of disjoint ownership lacks, fetched from the blocks
// that own those nodes (RenderOptions::fetch_ghost_layers): with fewer than
// two layers on a side that faces a neighbour, the central normals, the
// hit correction and the straddling samples of the cells along that face
// would fall back to one-sided differences where the assembled grid reads
// the nodes beyond. The block is then re-held as a copy of its readable
// nodes with the missing layers filled in; a block that lacks nothing
// keeps its view of the caller's array. Internal (never installed): the
// entry points and vismo::Renderer call it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vismo/communicator.hpp"
#include "vismo/field_set.hpp"
#include "vismo/scene.hpp"
#include "vismo/stats.hpp"

namespace vismo::detail {

/// The blocks to render: `blocks` with each completed field re-held as a
/// view of a copy that `arrays` keeps alive.
struct CompletedBlocks {
  std::vector<FieldSet> blocks;
  std::vector<std::shared_ptr<const void>> arrays;
  std::uint64_t fetched_nodes = 0;  ///< nodes filled from other blocks, this rank
  double seconds = 0;               ///< wall time of the completion, this rank
};

/// The completion's time and nodes in a frame's statistics.
inline void add_ghost_stats(RenderStats& stats, const CompletedBlocks& completed) {
  stats.stages.ghost_layers += completed.seconds;
  stats.ghost_nodes_fetched += completed.fetched_nodes;
}

/// The fields whose blocks a scene completes: those of its isosurfaces and
/// volume (empty: each block's first field), none when
/// options.fetch_ghost_layers is off. Slices read only the nodes of the
/// cells they cut.
std::vector<std::string> fields_fetching_ghosts(const Scene& scene);

/// One process: the layers each block lacks, from the other blocks given,
/// copied on `threads` threads (0: every core this process may use).
CompletedBlocks complete_ghost_layers(const std::vector<FieldSet>& blocks, const std::vector<std::string>& fields,
                                      int threads);
inline CompletedBlocks complete_ghost_layers(const std::vector<FieldSet>& blocks, const Scene& scene) {
  return complete_ghost_layers(blocks, fields_fetching_ghosts(scene), scene.options.threads);
}

/// Collective: the layers each block of every rank lacks, from the blocks
/// of every rank (point-to-point messages of the missing nodes only).
/// `fetch` must be the same on every rank (checked: InvalidArgument on every
/// rank naming the ranks); an error on one rank reaches every rank.
CompletedBlocks complete_ghost_layers(Communicator& comm, const std::vector<FieldSet>& blocks,
                                      const std::vector<std::string>& fields, bool fetch, int threads);
inline CompletedBlocks complete_ghost_layers(Communicator& comm, const std::vector<FieldSet>& blocks,
                                             const Scene& scene) {
  return complete_ghost_layers(comm, blocks, fields_fetching_ghosts(scene), scene.options.fetch_ghost_layers,
                               scene.options.threads);
}

}  // namespace vismo::detail
