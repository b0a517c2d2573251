// Non-owning views of a simulation's scalar field on a Cartesian grid.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <variant>

#include "vismo/error.hpp"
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

/// How the array behind a view is laid out. `ghost` layers surround the
/// interior on every side; zero strides mean "contiguous, x fastest" over the
/// allocated (interior + 2*ghost) extent.
struct FieldLayout {
  int ghost = 0;
  Strides3 strides{};
};

/// A read-only view of node-centred values `T` (float or double) on a
/// Cartesian grid; never copies the data.
///
/// World position of interior node (i, j, k) is origin + (i, j, k) * spacing,
/// 0 <= i < dims.x. Ghost nodes have indices -ghost..-1 and dims..dims+ghost-1.
/// `data` points at the first allocated element: the node (-ghost, -ghost, -ghost).
/// The block covers the world box spanned by its interior nodes.
template <class T>
class FieldView {
  static_assert(std::is_same_v<T, float> || std::is_same_v<T, double>,
                "vismo renders float and double fields");

 public:
  using value_type = T;

  FieldView() = default;

  /// Throws InvalidArgument naming `name` for null data, fewer than two nodes
  /// along an axis, non-finite origin, non-finite or non-positive spacing,
  /// negative ghost layers or zero strides.
  FieldView(const T* data, Dims3 dims, Vec3d origin = {0, 0, 0}, Vec3d spacing = {1, 1, 1},
            FieldLayout layout = {}, std::string name = "field")
      : dims_(dims), origin_(origin), spacing_(spacing), ghost_(layout.ghost), name_(std::move(name)) {
    if (data == nullptr) fail("has null data");
    if (dims.x < 2 || dims.y < 2 || dims.z < 2)
      fail("needs at least 2 nodes per axis, got " + dims_string());
    constexpr std::int64_t kMaxNodesPerAxis = std::int64_t{1} << 30;
    if (dims.x > kMaxNodesPerAxis || dims.y > kMaxNodesPerAxis || dims.z > kMaxNodesPerAxis)
      fail("has implausible dims " + dims_string());
    if (!is_finite(origin)) fail("has a non-finite origin");
    if (!is_finite(spacing) || !(spacing.x > 0) || !(spacing.y > 0) || !(spacing.z > 0))
      fail("needs finite, positive spacing");
    if (ghost_ < 0) fail("has a negative number of ghost layers");
    Strides3 s = layout.strides;
    if (s.x == 0 && s.y == 0 && s.z == 0) {
      const std::ptrdiff_t ax = static_cast<std::ptrdiff_t>(dims.x) + 2 * ghost_;
      const std::ptrdiff_t ay = static_cast<std::ptrdiff_t>(dims.y) + 2 * ghost_;
      s = {1, ax, ax * ay};
    } else if (s.x == 0 || s.y == 0 || s.z == 0) {
      fail("has a zero stride");
    }
    strides_ = s;
    first_ = data + ghost_ * (s.x + s.y + s.z);
  }

  const std::string& name() const { return name_; }
  Dims3 dims() const { return dims_; }
  Strides3 strides() const { return strides_; }
  int ghost() const { return ghost_; }
  Vec3d origin() const { return origin_; }
  Vec3d spacing() const { return spacing_; }

  /// Pointer to interior node (0, 0, 0); ghost nodes sit at negative offsets.
  const T* first_node() const { return first_; }

  /// Offset in elements of node (i, j, k) from first_node(); ghosts allowed.
  std::ptrdiff_t offset(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::ptrdiff_t>(i) * strides_.x + static_cast<std::ptrdiff_t>(j) * strides_.y +
           static_cast<std::ptrdiff_t>(k) * strides_.z;
  }
  T operator()(std::int64_t i, std::int64_t j, std::int64_t k) const { return first_[offset(i, j, k)]; }

  /// World-space box spanned by the interior nodes.
  Box3 bounds() const {
    return {origin_, origin_ + mul(spacing_, Vec3d{static_cast<double>(dims_.x - 1),
                                                   static_cast<double>(dims_.y - 1),
                                                   static_cast<double>(dims_.z - 1)})};
  }

  std::int64_t interior_node_count() const { return dims_.x * dims_.y * dims_.z; }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidArgument("field '" + name_ + "' " + what);
  }
  std::string dims_string() const {
    return std::to_string(dims_.x) + "x" + std::to_string(dims_.y) + "x" + std::to_string(dims_.z);
  }

  const T* first_ = nullptr;
  Dims3 dims_{};
  Strides3 strides_{};
  Vec3d origin_{};
  Vec3d spacing_{1, 1, 1};
  int ghost_ = 0;
  std::string name_ = "field";
};

/// Throws the InvalidArgument for node (i, j, k) of `field` holding a value
/// vismo cannot use (NaN or infinite); `detail` may say more.
[[noreturn]] inline void throw_non_finite_node(const std::string& field, std::int64_t i, std::int64_t j,
                                               std::int64_t k, const std::string& detail = "") {
  throw InvalidArgument("field '" + field + "' has a non-finite value at node (" + std::to_string(i) + ", " +
                        std::to_string(j) + ", " + std::to_string(k) + ")" + detail);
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
