#include "block_decomposition.hpp"

#include <stdexcept>
#include <string>

namespace insitu_demo {

BlockDecomposition::BlockDecomposition(MPI_Comm comm, int global_nodes) : global_nodes_(global_nodes) {
  int ranks = 0;
  MPI_Comm_size(comm, &ranks);
  MPI_Dims_create(ranks, 3, blocks_.data());
  if (global_nodes < blocks_[0] || global_nodes < blocks_[1] || global_nodes < blocks_[2])
    throw std::invalid_argument(std::to_string(global_nodes) + " nodes per axis cannot be cut into " +
                                std::to_string(blocks_[0]) + "x" + std::to_string(blocks_[1]) + "x" +
                                std::to_string(blocks_[2]) + " blocks");
  const int periodic[3] = {1, 1, 1};
  // No reordering: rank r of `comm` is rank r of the blocks, as the
  // renderer's communicator (made from `comm` or cart()) numbers them.
  MPI_Cart_create(comm, 3, blocks_.data(), periodic, /*reorder*/ 0, &cart_);
  MPI_Comm_rank(cart_, &rank_);
  MPI_Cart_coords(cart_, rank_, 3, coords_.data());
  for (std::size_t a = 0; a < 3; ++a) {
    const int base = global_nodes / blocks_[a], longer = global_nodes % blocks_[a], c = coords_[a];
    owned_[a] = base + (c < longer ? 1 : 0);
    first_[a] = c * base + (c < longer ? c : longer);
    MPI_Cart_shift(cart_, static_cast<int>(a), 1, &below_[a], &above_[a]);
  }
}

BlockDecomposition::~BlockDecomposition() {
  if (cart_ != MPI_COMM_NULL) MPI_Comm_free(&cart_);
}

}  // namespace insitu_demo
