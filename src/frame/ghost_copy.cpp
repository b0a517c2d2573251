// The copy a completed block's field is re-held in.
#include "frame/ghost_copy.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <new>
#include <string>

#include "thread_count.hpp"
#include "vismo/detail/float_bits.hpp"

namespace vismo::detail {
namespace {

// Calls visit(x, y, z, count) for each x row of the piece: the row's first
// global node and its length.
template <class F>
void for_each_row(const GhostPiece& p, F&& visit) {
  const NodeBox& b = p.box;
  for (std::int64_t z = b.lo[2]; z < b.hi[2]; ++z)
    for (std::int64_t y = b.lo[1]; y < b.hi[1]; ++y) visit(b.lo[0], y, z, static_cast<std::size_t>(b.hi[0] - b.lo[0]));
}

// `v` as a D. A double beyond float (or a NaN) becomes a float NaN, tested
// on its bits: the conversion would raise FE_OVERFLOW (FE_INVALID for a
// signalling NaN), and a host that traps them would die; the NaN makes the
// frame's check of the copy's ghost nodes throw, naming the field.
template <class D, class S>
D converted(S v) {
  if constexpr (std::is_same_v<D, float> && std::is_same_v<S, double>) {
    return holds_in_float(v) ? static_cast<float>(v) : std::numeric_limits<float>::quiet_NaN();
  } else {
    return static_cast<D>(v);
  }
}

// The owner's values of the piece's row from global node (x, y, z) on,
// converted to dst's type.
template <class View, class D>
void read_owned_row(const View& view, const GhostPiece& p, const GhostExtent& owner, std::int64_t x, std::int64_t y,
                    std::int64_t z, std::size_t count, D* dst) {
  const std::int64_t i = x - p.shift[0] - owner.first[0], j = y - p.shift[1] - owner.first[1],
                     k = z - p.shift[2] - owner.first[2];
  for (std::size_t n = 0; n < count; ++n) dst[n] = converted<D>(view(i + static_cast<std::int64_t>(n), j, k));
}

// `count` values of type S from the message, converted to dst's type.
template <class S, class D>
void read_message_row(ByteReader& message, std::size_t count, std::vector<S>& scratch, D* dst) {
  scratch.resize(count);
  message.get_bytes(scratch.data(), count * sizeof(S));
  for (std::size_t n = 0; n < count; ++n) dst[n] = converted<D>(scratch[n]);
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

// read(x, y, z, count, dst) writes the row's values, converted, to dst.
template <class V>
void CompletedArray::fill(const GhostPiece& p, const V& read) {
  std::visit(
      [&](auto& values) {
        for_each_row(p, [&](std::int64_t x, std::int64_t y, std::int64_t z, std::size_t count) {
          const std::int64_t at = ((z - base_[2]) * extent_nodes_[1] + (y - base_[1])) * extent_nodes_[0] + (x - base_[0]);
          read(x, y, z, count, values->data() + at);
        });
      },
      values_);
}

void CompletedArray::fill_from(const GhostPiece& p, const AnyField& owner, const GhostExtent& o) {
  std::visit(
      [&](const auto& view) {
        fill(p, [&](std::int64_t x, std::int64_t y, std::int64_t z, std::size_t count, auto* dst) {
          read_owned_row(view, p, o, x, y, z, count, dst);
        });
      },
      owner);
}

void CompletedArray::fill_from(const GhostPiece& p, ByteReader& message, bool owner_double) {
  std::vector<double> doubles;
  std::vector<float> floats;
  fill(p, [&](std::int64_t, std::int64_t, std::int64_t, std::size_t count, auto* dst) {
    if (owner_double) read_message_row(message, count, doubles, dst);
    else read_message_row(message, count, floats, dst);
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

RankCompletion::RankCompletion(const GhostPlan& plan, const std::vector<GhostExtent>& extents,
                               const std::vector<FieldSet>& blocks, int rank)
    : plan_(plan), extents_(extents), rank_(rank), arrays_(extents.size()) {
  for (const GhostTarget& t : plan.targets) {
    const GhostExtent& e = extents[t.extent];
    if (e.rank == rank) arrays_[t.extent].emplace(blocks[e.block][e.field], e, t);
  }
  for (const GhostPiece& p : plan.pieces) {
    const GhostExtent &target = extents[p.target], &owner = extents[p.owner];
    if (target.rank != rank || owner.rank != rank) continue;
    arrays_[p.target]->fill_from(p, blocks[owner.block][owner.field], owner);
    fetched_ += p.fetched;
  }
}

void RankCompletion::fill_from(const GhostPiece& p, ByteReader& message, bool owner_double) {
  arrays_[p.target]->fill_from(p, message, owner_double);
  fetched_ += p.fetched;
}

void RankCompletion::finish(int threads, CompletedBlocks& out) {
  for (const GhostTarget& t : plan_.targets) {
    const GhostExtent& e = extents_[t.extent];
    if (e.rank != rank_) continue;
    out.blocks[e.block][e.field] = arrays_[t.extent]->finish(threads);
    out.arrays.push_back(arrays_[t.extent]->storage());
  }
  out.fetched_nodes += fetched_;
}

void pack_piece(const GhostPiece& p, const AnyField& owner, const GhostExtent& o, ByteWriter& out) {
  std::visit(
      [&](const auto& view) {
        using T = typename std::decay_t<decltype(view)>::value_type;
        std::vector<T> row;
        for_each_row(p, [&](std::int64_t x, std::int64_t y, std::int64_t z, std::size_t count) {
          row.resize(count);
          read_owned_row(view, p, o, x, y, z, count, row.data());
          out.put_bytes(row.data(), count * sizeof(T));
        });
      },
      owner);
}

}  // namespace vismo::detail
