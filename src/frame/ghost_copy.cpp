// The copy a completed block's field is re-held in.
#include "frame/ghost_copy.hpp"

#include <algorithm>
#include <cstring>
#include <new>
#include <string>

#include "thread_count.hpp"

namespace vismo::detail {
namespace {

// Calls visit(gx, gy, gz, x0, count) for each x row of the piece: the row's
// first global node and its length.
template <class F>
void for_each_row(const GhostPiece& p, F&& visit) {
  for (std::int64_t z = p.lo[2]; z < p.hi[2]; ++z)
    for (std::int64_t y = p.lo[1]; y < p.hi[1]; ++y) visit(p.lo[0], y, z, static_cast<std::size_t>(p.hi[0] - p.lo[0]));
}

template <class V>
std::shared_ptr<V> allocate(const std::int64_t* extent) {
  return std::make_shared<V>(static_cast<std::size_t>(extent[0] * extent[1] * extent[2]));
}

}  // namespace

CompletedArray::CompletedArray(const AnyField& field, const GhostExtent& extent, const GhostTarget& target)
    : field_(field), extent_(extent), target_(target) {
  for (int a = 0; a < 3; ++a) {
    base_[a] = extent.first[a] - target.below[a];
    extent_nodes_[a] = target.below[a] + extent.owned[a] + target.above[a];
  }
  try {
    if (std::holds_alternative<FieldView<double>>(field)) values_ = allocate<Values<double>>(extent_nodes_);
    else values_ = allocate<Values<float>>(extent_nodes_);
  } catch (const std::bad_alloc&) {
    throw Error("field '" + field_name(field) + "': out of memory for the copy with the ghost layers it lacks (" +
                std::to_string(extent_nodes_[0]) + "x" + std::to_string(extent_nodes_[1]) + "x" +
                std::to_string(extent_nodes_[2]) +
                " nodes; RenderOptions::fetch_ghost_layers = false renders the array as it is)");
  }
}

std::uint64_t CompletedArray::nodes_not_held(const GhostPiece& p) const {
  std::uint64_t inside = 1;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t lo = std::max(p.lo[a], extent_.first[a] - extent_.below[a]);
    const std::int64_t hi = std::min(p.hi[a], extent_.first[a] + extent_.owned[a] + extent_.above[a]);
    inside *= hi > lo ? static_cast<std::uint64_t>(hi - lo) : 0;
  }
  return p.nodes() - inside;
}

// read(gx, gy, gz, count, dst) writes the row's values, converted, to dst.
template <class V>
std::uint64_t CompletedArray::fill(const GhostPiece& p, const V& read) {
  std::visit(
      [&](auto& values) {
        for_each_row(p, [&](std::int64_t x, std::int64_t y, std::int64_t z, std::size_t count) {
          const std::int64_t at = ((z - base_[2]) * extent_nodes_[1] + (y - base_[1])) * extent_nodes_[0] + (x - base_[0]);
          read(x, y, z, count, values->data() + at);
        });
      },
      values_);
  return nodes_not_held(p);
}

std::uint64_t CompletedArray::fill_from(const GhostPiece& p, const AnyField& owner, const GhostExtent& o) {
  return std::visit(
      [&](const auto& view) {
        return fill(p, [&](std::int64_t x, std::int64_t y, std::int64_t z, std::size_t count, auto* dst) {
          const std::int64_t i = x - p.shift[0] - o.first[0], j = y - p.shift[1] - o.first[1],
                             k = z - p.shift[2] - o.first[2];
          for (std::size_t n = 0; n < count; ++n)
            dst[n] = static_cast<std::remove_pointer_t<decltype(dst)>>(view(i + static_cast<std::int64_t>(n), j, k));
        });
      },
      owner);
}

std::uint64_t CompletedArray::fill_from(const GhostPiece& p, ByteReader& message, bool owner_double) {
  std::vector<double> doubles;
  std::vector<float> floats;
  return fill(p, [&](std::int64_t, std::int64_t, std::int64_t, std::size_t count, auto* dst) {
    using T = std::remove_pointer_t<decltype(dst)>;
    if (owner_double) {
      doubles.resize(count);
      message.get_bytes(doubles.data(), count * sizeof(double));
      for (std::size_t n = 0; n < count; ++n) dst[n] = static_cast<T>(doubles[n]);
    } else {
      floats.resize(count);
      message.get_bytes(floats.data(), count * sizeof(float));
      for (std::size_t n = 0; n < count; ++n) dst[n] = static_cast<T>(floats[n]);
    }
  });
}

AnyField CompletedArray::finish(int threads) {
  return std::visit(
      [&](const auto& view) -> AnyField {
        using T = typename std::decay_t<decltype(view)>::value_type;
        Values<T>& values = *std::get<std::shared_ptr<Values<T>>>(values_);
        const std::int64_t count = extent_.below[0] + extent_.owned[0] + extent_.above[0];
        const std::int64_t planes = extent_.below[2] + extent_.owned[2] + extent_.above[2];
        run_in_bands(threads, static_cast<std::size_t>(planes), 4, [&](std::size_t begin, std::size_t end) {
          for (std::int64_t k = static_cast<std::int64_t>(begin) - extent_.below[2];
               k < static_cast<std::int64_t>(end) - extent_.below[2]; ++k)
            for (std::int64_t j = -extent_.below[1]; j < extent_.owned[1] + extent_.above[1]; ++j) {
              const std::int64_t i = -extent_.below[0];
              T* dst = values.data() +
                       ((k + target_.below[2]) * extent_nodes_[1] + (j + target_.below[1])) * extent_nodes_[0] +
                       (i + target_.below[0]);
              const T* src = view.first_node() + view.offset(i, j, k);
              if (view.strides().x == 1) std::memcpy(dst, src, static_cast<std::size_t>(count) * sizeof(T));
              else
                for (std::int64_t n = 0; n < count; ++n) dst[n] = view(i + n, j, k);
            }
        });
        FieldLayout layout;
        GhostWidths ghosts;
        for (int a = 0; a < 3; ++a) {
          ghosts.lo[a] = target_.below[a];
          ghosts.hi[a] = target_.above[a];
        }
        layout.ghosts = ghosts;
        layout.allocated = {extent_nodes_[0], extent_nodes_[1], extent_nodes_[2]};
        layout.placement = view.placement();
        // origin() is already where the first owned value sits (a cell
        // centre for cell-centred fields): taken as is, bit for bit.
        layout.centring = Centring::node;
        return FieldView<T>(values.data(), view.owned_dims(), view.origin(), view.spacing(), layout, view.name());
      },
      field_);
}

std::shared_ptr<const void> CompletedArray::storage() const {
  return std::visit([](const auto& values) -> std::shared_ptr<const void> { return values; }, values_);
}

void pack_piece(const GhostPiece& p, const AnyField& owner, const GhostExtent& o, ByteWriter& out) {
  std::visit(
      [&](const auto& view) {
        using T = typename std::decay_t<decltype(view)>::value_type;
        std::vector<T> row;
        for_each_row(p, [&](std::int64_t x, std::int64_t y, std::int64_t z, std::size_t count) {
          row.resize(count);
          const std::int64_t i = x - p.shift[0] - o.first[0], j = y - p.shift[1] - o.first[1],
                             k = z - p.shift[2] - o.first[2];
          for (std::size_t n = 0; n < count; ++n) row[n] = view(i + static_cast<std::int64_t>(n), j, k);
          out.put_bytes(row.data(), count * sizeof(T));
        });
      },
      owner);
}

}  // namespace vismo::detail
