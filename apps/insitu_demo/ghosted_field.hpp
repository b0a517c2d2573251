// A block's values with one ghost layer on every side, x fastest: owned
// node (i, j, k) for 0 <= i < owned.x, ghosts at -1 and owned.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

namespace insitu_demo {

struct GhostedField {
  explicit GhostedField(std::array<int, 3> owned_nodes)
      : owned(owned_nodes),
        allocated{owned_nodes[0] + 2, owned_nodes[1] + 2, owned_nodes[2] + 2},
        values(static_cast<std::size_t>(allocated[0]) * allocated[1] * allocated[2], 0.0) {}

  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i + 1) +
           static_cast<std::size_t>(allocated[0]) * (static_cast<std::size_t>(j + 1) +
                                                     static_cast<std::size_t>(allocated[1]) * static_cast<std::size_t>(k + 1));
  }
  double& at(int i, int j, int k) { return values[index(i, j, k)]; }
  double at(int i, int j, int k) const { return values[index(i, j, k)]; }

  std::array<int, 3> owned;
  std::array<int, 3> allocated;  ///< owned + 2 along each axis
  std::vector<double> values;
};

}  // namespace insitu_demo
