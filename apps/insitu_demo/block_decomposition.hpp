// The periodic cube of N^3 nodes cut into a 3-D grid of blocks over the
// ranks (MPI_Dims_create, MPI_Cart_create): each rank owns a disjoint box of
// nodes, the first blocks along an axis one node longer when N does not
// divide evenly.
#pragma once

#include <mpi.h>

#include <array>

namespace insitu_demo {

class BlockDecomposition {
 public:
  /// Collective over `comm`. Throws std::invalid_argument when a block would
  /// own no node along some axis.
  BlockDecomposition(MPI_Comm comm, int global_nodes);
  ~BlockDecomposition();
  BlockDecomposition(const BlockDecomposition&) = delete;
  BlockDecomposition& operator=(const BlockDecomposition&) = delete;

  /// The Cartesian communicator, periodic along every axis.
  MPI_Comm cart() const { return cart_; }
  int rank() const { return rank_; }
  int global_nodes() const { return global_nodes_; }
  /// Blocks along x, y and z.
  const std::array<int, 3>& blocks() const { return blocks_; }
  /// Global index of this rank's first owned node, and how many it owns.
  const std::array<int, 3>& first() const { return first_; }
  const std::array<int, 3>& owned() const { return owned_; }
  /// The ranks below and above this one along `axis` (periodic).
  int neighbour_below(int axis) const { return below_[static_cast<std::size_t>(axis)]; }
  int neighbour_above(int axis) const { return above_[static_cast<std::size_t>(axis)]; }

 private:
  MPI_Comm cart_ = MPI_COMM_NULL;
  int rank_ = 0;
  int global_nodes_ = 0;
  std::array<int, 3> blocks_{0, 0, 0}, coords_{0, 0, 0}, first_{0, 0, 0}, owned_{0, 0, 0};
  std::array<int, 3> below_{0, 0, 0}, above_{0, 0, 0};
};

}  // namespace insitu_demo
