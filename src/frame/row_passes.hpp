// What the automatic step's passes over a field's rows of cells (the
// gradient, volume_step.cpp; the normals' turn, normal_turn.cpp) share:
// where a backend's unit-stride float row fold applies, with the float
// bounds it takes, and the rows of a view's planes shared among threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "thread_count.hpp"
#include "vismo/detail/visible_gradient_row.hpp"
#include "vismo/field.hpp"

namespace vismo::detail {

/// A backend's float row fold `Rows` for the rows of a view: set where it
/// applies (float nodes of unit stride along x, more than one node), with
/// [lo, hi] as float bounds (float_bounds, which take the same cells);
/// null otherwise, where the reference fold runs.
template <class Rows>
struct FloatRowFold {
  Rows rows = nullptr;
  bool none = false;  // no float lies in [lo, hi]: no cell counts
  float lo = 0.0f, hi = 0.0f;

  template <class T>
  FloatRowFold(const FieldView<T>& v, double lo_value, double hi_value, Rows backend_rows) {
    if constexpr (std::is_same_v<T, float>)
      if (backend_rows != nullptr && v.strides().x == 1 && v.dims().x > 1) {
        rows = backend_rows;
        none = !float_bounds(lo_value, hi_value, lo, hi);
      }
  }
};

/// row(j, k) for rows j of planes k, `rows_per_plane` by `planes`, the
/// planes shared among `threads` workers, each keeping merge() of its rows'
/// results from `identity`; the merge of the workers' (a maximum or a
/// minimum: the same whatever the share).
template <class Row, class Merge>
double fold_rows(int threads, std::int64_t planes, std::int64_t rows_per_plane, double identity, Row row,
                 Merge merge) {
  std::vector<double> partial(static_cast<std::size_t>(threads), identity);
  std::atomic<std::int64_t> next_plane{0};
  run_workers(threads, [&](int t) {
    double folded = identity;
    for (std::int64_t k = next_plane++; k < planes; k = next_plane++)
      for (std::int64_t j = 0; j < rows_per_plane; ++j) folded = merge(folded, row(j, k));
    partial[static_cast<std::size_t>(t)] = folded;
  });
  double folded = identity;
  for (const double p : partial) folded = merge(folded, p);
  return folded;
}

}  // namespace vismo::detail
