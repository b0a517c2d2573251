// How a block sits in the global grid: ghost widths per side, the global
// index of its first owned node, the global node count, periodic axes, and
// whether neighbouring blocks share their face nodes or own disjoint nodes.
#pragma once

#include <cstdint>

namespace vismo {

/// A node index along x, y and z, in the global grid or a block's own.
struct Index3 {
  std::int64_t x = 0, y = 0, z = 0;
  constexpr std::int64_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
};

/// Ghost layers (in nodes) below the first owned node (`lo`) and above the
/// last (`hi`) along x, y and z; the two sides and the axes may differ.
struct GhostWidths {
  int lo[3] = {0, 0, 0};
  int hi[3] = {0, 0, 0};
};

/// Who renders the nodes two neighbouring blocks both hold.
enum class Ownership {
  /// Neighbours share their common face nodes (each block's last node is the
  /// next block's first): the owned nodes span every cell already.
  shared_faces,
  /// Every node of the global grid is owned by exactly one block, as
  /// finite-difference codes hold their data: the cell between a block's last
  /// owned node and its neighbour's first is rendered by the lower block,
  /// from its first high ghost layer.
  disjoint,
};

/// Where the values of a field sit.
enum class Centring {
  node,  ///< at the nodes: origin is the first owned node
  cell,  ///< at cell centres (finite volumes): origin is the low corner of the first owned cell
};

/// A block's place in the global grid (index space of nodes, or of cells
/// for cell-centred fields).
struct GridPlacement {
  Index3 offset;  ///< global index of the block's first owned node
  Index3 global;  ///< global node count along each axis
  bool periodic[3] = {false, false, false};  ///< axes whose last node wraps to node 0
  Ownership ownership = Ownership::disjoint;
};

}  // namespace vismo
