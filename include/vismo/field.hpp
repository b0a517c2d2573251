// Non-owning views of a simulation's scalar field on a Cartesian grid.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <variant>

#include "vismo/error.hpp"
#include "vismo/grid_placement.hpp"
#include "vismo/vec3.hpp"

namespace vismo {

/// Number of interior grid nodes along x, y and z.
struct Dims3 {
  std::int64_t x = 0, y = 0, z = 0;
  constexpr std::int64_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
};

/// Distance in elements (not bytes) between neighbouring nodes along each axis.
struct Strides3 {
  std::ptrdiff_t x = 0, y = 0, z = 0;
  constexpr std::ptrdiff_t operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
};

/// How the array behind a view is laid out and where the block sits in the
/// global grid. `ghost` layers surround the owned nodes on every side unless
/// `ghosts` gives each side its own width; zero strides mean "contiguous, x
/// fastest" over the allocated extent (`allocated`, or owned + ghosts).
/// A view never reaches past `allocated` when it is given (checked).
struct FieldLayout {
  int ghost = 0;
  Strides3 strides{};
  std::optional<GhostWidths> ghosts{};        ///< per side and axis; overrides `ghost`
  Dims3 allocated{};                          ///< allocated nodes per axis, ghosts included (0: not given)
  std::optional<GridPlacement> placement{};   ///< the block's place in the global grid
  Centring centring = Centring::node;
};

/// A read-only view of values `T` (float or double) on a Cartesian grid;
/// never copies the data.
///
/// `dims` counts the nodes the block owns; world position of owned node
/// (i, j, k) is origin + (i, j, k) * spacing (for cell-centred fields origin
/// is the low corner of the first owned cell and values sit half a cell in).
/// Ghost nodes have indices -lo..-1 and dims..dims+hi-1. `data` points at the
/// first allocated element: the node (-lo.x, -lo.y, -lo.z).
///
/// The block renders the box of its rendered nodes, dims(): its owned nodes,
/// plus, for disjoint ownership, the first high ghost node along each axis
/// where a neighbour follows (or the axis is periodic and wraps), so that
/// every cell of the global grid is rendered by exactly one block.
template <class T>
class FieldView {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>,
                "vismo renders float and double fields");

 public:
  using value_type = T;

  FieldView() = default;

  /// Throws InvalidArgument naming `name` for null data, fewer than two
  /// rendered nodes along an axis, non-finite origin, non-finite or
  /// non-positive spacing, negative ghost layers, zero strides, a view that
  /// reaches past `layout.allocated`, a placement outside the global grid,
  /// or a disjoint block without the ghost node its gap cell needs.
  FieldView(const T* data, Dims3 dims, Vec3d origin = {0, 0, 0}, Vec3d spacing = {1, 1, 1},
            FieldLayout layout = {}, std::string name = "field")
      : owned_(dims), dims_(dims), origin_(origin), spacing_(spacing), name_(std::move(name)) {
    if (data == nullptr) fail("has null data");
    constexpr std::int64_t kMaxNodesPerAxis = std::int64_t{1} << 30;
    if (dims.x > kMaxNodesPerAxis || dims.y > kMaxNodesPerAxis || dims.z > kMaxNodesPerAxis)
      fail("has implausible dims " + dims_string(dims));
    if (!is_finite(origin)) fail("has a non-finite origin");
    if (!is_finite(spacing) || !(spacing.x > 0) || !(spacing.y > 0) || !(spacing.z > 0))
      fail("needs finite, positive spacing");
    set_ghosts(layout);
    set_strides(layout);
    first_ = data + ghost_lo_[0] * strides_.x + ghost_lo_[1] * strides_.y + ghost_lo_[2] * strides_.z;
    if (layout.placement) place(*layout.placement);
    if (dims_.x < 2 || dims_.y < 2 || dims_.z < 2)
      fail("needs at least 2 nodes per axis (owned, plus the gap node of a disjoint block), got " + dims_string(dims_));
    // Cell averages are samples at the cell centres.
    if (layout.centring == Centring::cell) origin_ = origin_ + spacing_ * 0.5;
    centring_ = layout.centring;
  }

  const std::string& name() const { return name_; }
  /// The same view (array, layout, placement) under another name.
  FieldView renamed(std::string name) const {
    FieldView copy = *this;
    copy.name_ = std::move(name);
    return copy;
  }
  /// Nodes the block renders (owned nodes plus any gap node, see above).
  Dims3 dims() const { return dims_; }
  /// Nodes the block owns (what statistics count).
  Dims3 owned_dims() const { return owned_; }
  Strides3 strides() const { return strides_; }
  /// The fewest ghost layers beyond the rendered nodes on any side.
  int ghost() const {
    int g = ghost_lo_[0];
    for (int a = 0; a < 3; ++a) g = std::min({g, ghost_lo_[a], ghost_hi_[a]});
    return g;
  }
  /// Ghost layers readable below node 0 and above node dims()-1 along `axis`.
  int ghost_below(int axis) const { return ghost_lo_[axis]; }
  int ghost_above(int axis) const { return ghost_hi_[axis]; }
  /// World position of node (0, 0, 0) (a cell centre for cell-centred fields).
  Vec3d origin() const { return origin_; }
  Vec3d spacing() const { return spacing_; }
  Centring centring() const { return centring_; }
  const std::optional<GridPlacement>& placement() const { return placement_; }

  /// Pointer to owned node (0, 0, 0); ghost nodes sit at negative offsets.
  const T* first_node() const { return first_; }

  /// Offset in elements of node (i, j, k) from first_node(); ghosts allowed.
  std::ptrdiff_t offset(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::ptrdiff_t>(i) * strides_.x + static_cast<std::ptrdiff_t>(j) * strides_.y +
           static_cast<std::ptrdiff_t>(k) * strides_.z;
  }
  T operator()(std::int64_t i, std::int64_t j, std::int64_t k) const { return first_[offset(i, j, k)]; }

  /// World-space box spanned by the rendered nodes.
  Box3 bounds() const {
    return {origin_, origin_ + mul(spacing_, Vec3d{static_cast<double>(dims_.x - 1),
                                                   static_cast<double>(dims_.y - 1),
                                                   static_cast<double>(dims_.z - 1)})};
  }

  std::int64_t interior_node_count() const { return owned_.x * owned_.y * owned_.z; }

  /// "node (i, j, k)" in the block's indices, and its global index when the
  /// view has a placement: what error messages about a node say.
  std::string node_text(std::int64_t i, std::int64_t j, std::int64_t k) const {
    std::string s = "node (" + index_string({i, j, k}) + ")";
    if (!placement_) return s;
    Index3 g{i + placement_->offset.x, j + placement_->offset.y, k + placement_->offset.z};
    std::int64_t* c[3] = {&g.x, &g.y, &g.z};
    for (int a = 0; a < 3; ++a)  // the wrap copy of a periodic axis is node 0
      if (placement_->periodic[a]) *c[a] = ((*c[a] % placement_->global[a]) + placement_->global[a]) % placement_->global[a];
    return s + " (global node (" + index_string(g) + "))";
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidArgument("field '" + name_ + "' " + what);
  }
  static std::string dims_string(Dims3 d) {
    return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
  }
  static std::string index_string(Index3 i) {
    return std::to_string(i.x) + ", " + std::to_string(i.y) + ", " + std::to_string(i.z);
  }
  static char axis_name(int axis) { return static_cast<char>('x' + axis); }

  void set_ghosts(const FieldLayout& layout) {
    for (int a = 0; a < 3; ++a) {
      ghost_lo_[a] = layout.ghosts ? layout.ghosts->lo[a] : layout.ghost;
      ghost_hi_[a] = layout.ghosts ? layout.ghosts->hi[a] : layout.ghost;
      if (ghost_lo_[a] < 0 || ghost_hi_[a] < 0) fail("has a negative number of ghost layers");
    }
  }

  // Strides (given, or contiguous over the allocated extent), and the check
  // that owned nodes and ghosts fit the allocated array when it is given.
  void set_strides(const FieldLayout& layout) {
    const Dims3 alloc = layout.allocated;
    const bool has_alloc = alloc.x != 0 || alloc.y != 0 || alloc.z != 0;
    std::int64_t extent[3];
    for (int a = 0; a < 3; ++a) {
      const std::int64_t needed = owned_[a] + ghost_lo_[a] + ghost_hi_[a];
      if (has_alloc && needed > alloc[a])
        fail("reaches past its allocated array along " + std::string(1, axis_name(a)) + ": " +
             std::to_string(owned_[a]) + " owned nodes and " + std::to_string(ghost_lo_[a]) + " + " +
             std::to_string(ghost_hi_[a]) + " ghost layers need " + std::to_string(needed) + " nodes, " +
             std::to_string(alloc[a]) + " allocated");
      extent[a] = has_alloc ? alloc[a] : needed;
    }
    Strides3 s = layout.strides;
    if (s.x == 0 && s.y == 0 && s.z == 0) {
      s = {1, static_cast<std::ptrdiff_t>(extent[0]), static_cast<std::ptrdiff_t>(extent[0] * extent[1])};
    } else if (s.x == 0 || s.y == 0 || s.z == 0) {
      fail("has a zero stride");
    } else if (has_alloc && s.x > 0 && s.y > 0 && s.z > 0) {
      // The last node the view reads, as an offset from the first allocated element.
      const std::int64_t last = (owned_.x + ghost_lo_[0] + ghost_hi_[0] - 1) * s.x +
                                (owned_.y + ghost_lo_[1] + ghost_hi_[1] - 1) * s.y +
                                (owned_.z + ghost_lo_[2] + ghost_hi_[2] - 1) * s.z;
      if (last >= alloc.x * alloc.y * alloc.z)
        fail("reaches past its allocated array: its strides put its last node at element " +
             std::to_string(last) + " of " + std::to_string(alloc.x * alloc.y * alloc.z));
    }
    strides_ = s;
  }

  // Checks the placement and, for disjoint ownership, takes in the gap node
  // to the next block (or the periodic wrap) from the first high ghost layer.
  void place(const GridPlacement& p) {
    for (int a = 0; a < 3; ++a) {
      const std::string axis(1, axis_name(a));
      if (p.global[a] < 2 || p.offset[a] < 0 || p.offset[a] + owned_[a] > p.global[a])
        fail("lies outside the global grid along " + axis + ": owned nodes " + std::to_string(p.offset[a]) +
             ".." + std::to_string(p.offset[a] + owned_[a] - 1) + " of " + std::to_string(p.global[a]));
      const bool at_end = p.offset[a] + owned_[a] == p.global[a];
      const bool gap = p.ownership == Ownership::disjoint ? !at_end || p.periodic[a] : at_end && p.periodic[a];
      if (!gap) continue;
      if (ghost_hi_[a] < 1)
        fail("needs a high ghost layer along " + axis + ": the cell from its last owned node (global " +
             std::to_string(p.offset[a] + owned_[a] - 1) + ") to the next " +
             (at_end ? "(the periodic wrap to node 0)" : "block's first node") + " is rendered by this block");
      ++(a == 0 ? dims_.x : (a == 1 ? dims_.y : dims_.z));
      --ghost_hi_[a];
    }
    placement_ = p;
  }

  const T* first_ = nullptr;
  Dims3 owned_{};
  Dims3 dims_{};
  Strides3 strides_{};
  Vec3d origin_{};
  Vec3d spacing_{1, 1, 1};
  int ghost_lo_[3] = {0, 0, 0};
  int ghost_hi_[3] = {0, 0, 0};
  Centring centring_ = Centring::node;
  std::optional<GridPlacement> placement_;
  std::string name_ = "field";
};

/// Throws the InvalidArgument for node (i, j, k) of `field` holding a value
/// vismo cannot use (NaN, infinite, or beyond float's largest / 8, whose
/// differences would leave float), with its global index when the view
/// has a placement; `detail` may say more.
template <class T>
[[noreturn]] void throw_non_finite_node(const FieldView<T>& field, std::int64_t i, std::int64_t j, std::int64_t k,
                                        const std::string& detail = "") {
  throw InvalidArgument("field '" + field.name() + "' has a non-finite value at " + field.node_text(i, j, k) +
                        detail);
}

/// One block of a rank's subdomain: a float or a double field view.
using AnyField = std::variant<FieldView<float>, FieldView<double>>;

inline const std::string& field_name(const AnyField& f) {
  return std::visit([](const auto& v) -> const std::string& { return v.name(); }, f);
}
inline Box3 field_bounds(const AnyField& f) {
  return std::visit([](const auto& v) { return v.bounds(); }, f);
}

}  // namespace vismo
