// Fills the ghost layer of a GhostedField from the neighbouring blocks of a
// periodic Cartesian decomposition: one MPI_Sendrecv pair per axis, the axes
// in turn, each face including the ghosts the earlier axes filled, so that
// edge and corner ghosts (which vismo reads for the cell towards the
// diagonal neighbour) arrive too.
#pragma once

#include <mpi.h>

#include <array>

#include "block_decomposition.hpp"
#include "ghosted_field.hpp"

namespace insitu_demo {

class HaloExchange {
 public:
  HaloExchange(const BlockDecomposition& decomposition, const GhostedField& shape);
  ~HaloExchange();
  HaloExchange(const HaloExchange&) = delete;
  HaloExchange& operator=(const HaloExchange&) = delete;

  /// Collective over the decomposition's communicator.
  void exchange(GhostedField& field) const;

 private:
  // Per axis, the one-node-thick slabs of the allocated array at index -1
  // (low ghost), 0 (first owned), owned-1 (last owned) and owned (high ghost).
  struct AxisSlabs {
    MPI_Datatype low_ghost, first_owned, last_owned, high_ghost;
  };
  const BlockDecomposition& decomposition_;
  std::array<AxisSlabs, 3> slabs_{};
};

}  // namespace insitu_demo
