#include "halo_exchange.hpp"

namespace insitu_demo {
namespace {

// The slab one node thick at allocated index `at` along `axis`, spanning the
// whole allocated extent of the other axes. MPI's subarray order is C's
// (slowest first), so the axes are given z, y, x.
MPI_Datatype slab(const GhostedField& shape, int axis, int at) {
  int sizes[3], subsizes[3], starts[3];
  for (int a = 0; a < 3; ++a) {
    const int c = 2 - a;
    sizes[c] = shape.allocated[static_cast<std::size_t>(a)];
    subsizes[c] = a == axis ? 1 : sizes[c];
    starts[c] = a == axis ? at : 0;
  }
  MPI_Datatype type;
  MPI_Type_create_subarray(3, sizes, subsizes, starts, MPI_ORDER_C, MPI_DOUBLE, &type);
  MPI_Type_commit(&type);
  return type;
}

}  // namespace

HaloExchange::HaloExchange(const BlockDecomposition& decomposition, const GhostedField& shape)
    : decomposition_(decomposition) {
  for (int a = 0; a < 3; ++a) {
    const int n = shape.owned[static_cast<std::size_t>(a)];
    // Allocated index = node index + 1.
    slabs_[static_cast<std::size_t>(a)] = {slab(shape, a, 0), slab(shape, a, 1), slab(shape, a, n), slab(shape, a, n + 1)};
  }
}

HaloExchange::~HaloExchange() {
  for (AxisSlabs& s : slabs_)
    for (MPI_Datatype* t : {&s.low_ghost, &s.first_owned, &s.last_owned, &s.high_ghost}) MPI_Type_free(t);
}

void HaloExchange::exchange(GhostedField& field) const {
  MPI_Comm comm = decomposition_.cart();
  double* data = field.values.data();
  for (int a = 0; a < 3; ++a) {
    const AxisSlabs& s = slabs_[static_cast<std::size_t>(a)];
    const int below = decomposition_.neighbour_below(a), above = decomposition_.neighbour_above(a);
    // The first owned slab goes down to become the lower block's high ghost;
    // the last owned slab goes up to become the upper block's low ghost.
    MPI_Sendrecv(data, 1, s.first_owned, below, 2 * a, data, 1, s.high_ghost, above, 2 * a, comm, MPI_STATUS_IGNORE);
    MPI_Sendrecv(data, 1, s.last_owned, above, 2 * a + 1, data, 1, s.low_ghost, below, 2 * a + 1, comm,
                 MPI_STATUS_IGNORE);
  }
}

}  // namespace insitu_demo
