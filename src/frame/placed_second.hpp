// The near-miss margin of placed blocks: the largest second differences of
// a field at the corners of the cells that hold a level, the same whatever
// the cut.
#pragma once

#include <array>

#include "vismo/detail/block_table.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// The largest |f(i+1) - 2 f(i) + f(i-1)| along x, y and z at the corners
/// of the cells of `view` (its rendered cells: the owned ones and any gap
/// cell) whose eight corners hold one of `levels` (lowest <= level <=
/// highest), counting a corner along an axis where its two neighbours
/// exist in the global grid (inside it, or across a periodic wrap) and in
/// the view's ghost layers. The cells are looked for in the macro cells
/// `active` marks for those levels (`table`'s), where every such cell lies.
/// Every cell of the global grid is rendered by one block and the ghost
/// layers hold its neighbours' values, so with one low and two high ghost
/// layers the maxima over the blocks are the assembled grid's, bit for
/// bit: a bound of the quadratic correction where a ray can meet a level
/// (quadratic_correction_bound) that every block shares. Zeros for a view
/// without a placement. The macro layers are shared among `threads`.
template <class T>
std::array<float, 3> level_cell_second_differences(const FieldView<T>& view, const BlockTable& table,
                                                   const CellMarks& active, const float* levels, int count,
                                                   int threads);

}  // namespace vismo::detail
