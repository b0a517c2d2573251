// Checks a C block description against itself and lays it onto a FieldView:
// its allocated extents, its ghost widths on every side and, when given, its
// place in the global grid.
#include "block_view.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

namespace vismo::detail {
namespace {

const char* const kAxisName[3] = {"x", "y", "z"};

[[noreturn]] void refuse(const std::string& field, const std::string& what) {
  throw InvalidArgument("field '" + field + "' " + what);
}

// Product of the extents, refusing any that are not positive or whose
// product overflows.
std::int64_t allocated_elements(const vismo_block& block, const std::string& field) {
  std::int64_t product = 1;
  for (int axis = 0; axis < 3; ++axis) {
    const std::int64_t n = block.allocated[axis];
    if (n <= 0)
      refuse(field, std::string("has allocated extent ") + std::to_string(n) + " along " + kAxisName[axis]);
    if (product > std::numeric_limits<std::int64_t>::max() / n)
      refuse(field, "has extents too large to address");
    product *= n;
  }
  return product;
}

void check_ghosts(const vismo_block& block, const std::string& field) {
  for (int axis = 0; axis < 3; ++axis) {
    const std::int64_t low = block.ghost_low[axis], high = block.ghost_high[axis];
    if (low < 0 || high < 0)
      refuse(field, std::string("has a negative ghost width along ") + kAxisName[axis]);
    const std::int64_t owned = block.allocated[axis] - low - high;
    if (owned < 2)
      refuse(field, std::string("has ") + std::to_string(owned) + " owned nodes along " + kAxisName[axis] +
                        " (allocated " + std::to_string(block.allocated[axis]) + ", ghosts " +
                        std::to_string(low) + " + " + std::to_string(high) + "); it needs at least 2");
  }
}

// The C enumeration read as the int a C caller stores: any value may come,
// and one outside the enumeration is no valid C++ value of it.
template <class Enum>
int stored_value(const Enum& value) {
  int stored = 0;
  static_assert(sizeof(stored) == sizeof(value), "C enumerations are stored as an int");
  std::memcpy(&stored, &value, sizeof(stored));
  return stored;
}

GridPlacement grid_placement(const vismo_block_placement& p, const std::string& field) {
  GridPlacement g;
  const int ownership = stored_value(p.ownership);
  if (ownership == VISMO_OWNERSHIP_DISJOINT)
    g.ownership = Ownership::disjoint;
  else if (ownership == VISMO_OWNERSHIP_SHARED_FACES)
    g.ownership = Ownership::shared_faces;
  else
    refuse(field, "has placement ownership " + std::to_string(ownership) +
                      " (VISMO_OWNERSHIP_DISJOINT or VISMO_OWNERSHIP_SHARED_FACES expected)");
  for (int axis = 0; axis < 3; ++axis) {
    if (p.periodic[axis] != 0 && p.periodic[axis] != 1)
      refuse(field, std::string("has placement periodic flag ") + std::to_string(p.periodic[axis]) + " along " +
                        kAxisName[axis] + " (0 or 1 expected)");
    g.periodic[axis] = p.periodic[axis] == 1;
  }
  // The ranges are FieldView's to check, with the owned nodes at hand.
  g.offset = {p.global_offset[0], p.global_offset[1], p.global_offset[2]};
  g.global = {p.global_dims[0], p.global_dims[1], p.global_dims[2]};
  return g;
}

template <class T>
FieldView<T> view_of(const vismo_block& block, const vismo_block_placement* placement, const std::string& field) {
  FieldLayout layout;
  if (placement != nullptr) layout.placement = grid_placement(*placement, field);
  layout.allocated = {block.allocated[0], block.allocated[1], block.allocated[2]};
  GhostWidths ghosts;
  for (int axis = 0; axis < 3; ++axis) {
    ghosts.lo[axis] = block.ghost_low[axis];
    ghosts.hi[axis] = block.ghost_high[axis];
  }
  layout.ghosts = ghosts;
  const Dims3 owned{block.allocated[0] - block.ghost_low[0] - block.ghost_high[0],
                    block.allocated[1] - block.ghost_low[1] - block.ghost_high[1],
                    block.allocated[2] - block.ghost_low[2] - block.ghost_high[2]};
  return FieldView<T>(static_cast<const T*>(block.data), owned, {block.origin[0], block.origin[1], block.origin[2]},
                      {block.spacing[0], block.spacing[1], block.spacing[2]}, layout, field);
}

}  // namespace

AnyField block_view(const vismo_block& block, const vismo_block_placement* placement, const std::string& field) {
  if (block.data == nullptr) refuse(field, "has a null data pointer");
  const int type = stored_value(block.type);
  if (type != VISMO_FLOAT32 && type != VISMO_FLOAT64)
    refuse(field, "has element type " + std::to_string(type) + " (VISMO_FLOAT32 or VISMO_FLOAT64 expected)");
  const std::int64_t expected = allocated_elements(block, field);
  if (block.element_count != expected)
    refuse(field, "holds " + std::to_string(block.element_count) + " elements but its allocated extents " +
                      std::to_string(block.allocated[0]) + "x" + std::to_string(block.allocated[1]) + "x" +
                      std::to_string(block.allocated[2]) + " make " + std::to_string(expected));
  check_ghosts(block, field);
  if (type == VISMO_FLOAT32) return view_of<float>(block, placement, field);
  return view_of<double>(block, placement, field);
}

}  // namespace vismo::detail
