// The automatic volume step's measure of how fast a shaded volume's
// normals turn: a pass over the field's cells, made only with shading.
#pragma once

#include "vismo/detail/normal_turn_row.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// The largest angle, in radians, between the forward-difference gradients
/// at the first and last corner of a cell (nodes (i, j, k) and
/// (i + 1, j + 1, k + 1), the gradient at each from the cell's own edges
/// there) over the cells of `field` with a value in [lo, hi]: the normal's
/// turn across a cell, pi / 2 where one of the two gradients vanishes and
/// the other not. Each cell lies whole in every block that holds it, so the
/// largest over the blocks does not depend on how they cut the grid. Cells
/// with a node beyond float (non-finite included) are skipped; 0 on a field
/// one node thick. Float rows of unit stride go through `rows` (a
/// backend's BackendOps::visible_normal_turn_row; null: the reference
/// fold), which gives the reference's result.
double visible_normal_turn(const AnyField& field, double lo, double hi, int threads, VisibleNormalTurnRowFloat rows);

}  // namespace vismo::detail
