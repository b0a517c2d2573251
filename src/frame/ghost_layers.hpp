// The plan of the ghost layers that blocks of disjoint ownership lack
// (vismo/detail/ghost_layers.hpp): which blocks to complete, to how many
// layers, and which owned nodes of which blocks fill them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "vismo/detail/ghost_layers.hpp"

namespace vismo::detail {

/// Layers below a block's first owned node and above its last (the gap
/// node counted) that a completed block holds on each side facing a
/// neighbour or a periodic wrap: what the gap cell's central normals and
/// second differences read (docs/compositing.md).
inline constexpr int kCompletedGhostLayers = 2;

/// One field of one block in global node indices: what a rank tells the
/// others about its blocks, and all the plan needs.
struct GhostExtent {
  int rank = 0;
  std::uint32_t block = 0;  ///< index in its rank's blocks
  std::uint32_t field = 0;  ///< index in its block's FieldSet
  std::string name;  ///< the scene's name for the field (empty: each block's first)
  bool is_double = false;  ///< the field's values are double (else float)
  std::int64_t first[3] = {0, 0, 0};   ///< global index of the first owned node
  std::int64_t owned[3] = {0, 0, 0};   ///< owned nodes
  std::int64_t global[3] = {0, 0, 0};  ///< global node count
  bool periodic[3] = {false, false, false};
  int below[3] = {0, 0, 0};  ///< readable layers below the first owned node
  int above[3] = {0, 0, 0};  ///< ... and above the last (the gap node included)
};

/// Global node indices [lo, hi) along each axis.
struct NodeBox {
  std::int64_t lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool empty() const { return hi[0] <= lo[0] || hi[1] <= lo[1] || hi[2] <= lo[2]; }
  std::uint64_t nodes() const {
    return empty() ? 0 : static_cast<std::uint64_t>((hi[0] - lo[0]) * (hi[1] - lo[1]) * (hi[2] - lo[2]));
  }
};

/// Nodes `owner` provides (owned, or its ghost layers beyond a face of the
/// global grid), shifted by whole periods, that fill part of a completed
/// block `target`: `box` in the target's global indices; the owner holds
/// them at box - shift.
struct GhostPiece {
  std::size_t target = 0, owner = 0;  ///< indices into the extents
  NodeBox box;
  std::int64_t shift[3] = {0, 0, 0};
  std::uint64_t fetched = 0;  ///< nodes of `box` the target did not hold before
};

/// A block to complete: its extent and the layers it will hold.
struct GhostTarget {
  std::size_t extent = 0;
  int below[3] = {0, 0, 0}, above[3] = {0, 0, 0};
};

/// What every rank computes alike from the same extents: the targets (each
/// extent lacking layers whose every missing node some block owns) and the
/// pieces that fill them, in target, then owner order.
struct GhostPlan {
  std::vector<GhostTarget> targets;
  std::vector<GhostPiece> pieces;
};
GhostPlan plan_ghost_layers(const std::vector<GhostExtent>& extents);

/// The extents of the `fields` (the scene's names for them, empty: each
/// block's first field) of these blocks of rank `rank` that have a
/// GridPlacement of disjoint ownership, in field, then block order; a
/// field two names pick is taken by the first.
std::vector<GhostExtent> ghost_extents(const std::vector<FieldSet>& blocks, const std::vector<std::string>& fields,
                                       int rank);

}  // namespace vismo::detail
