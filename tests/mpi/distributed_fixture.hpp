// A global test field cut into per-rank blocks (k-d splits along one, two or
// three axes), the scenes rendered from it, and image comparisons against
// the single-process render of the same blocks.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "vismo/composite.hpp"
#include "vismo/vismo.hpp"

namespace vismo::testing {

/// Inclusive node index ranges of one block of the global grid.
struct NodeBox {
  int lo[3];
  int hi[3];
};

/// A global field of nx x ny x nz nodes on [0, 2] x [0, 1] x [0, 1]
/// (spacing 2/(nx-1), 1/(ny-1), 1/(nz-1)): min over a few spheres of
/// |p - c| / r, so that level 1 is their union, crossing block faces.
class GlobalField {
 public:
  GlobalField(int nx, int ny, int nz) : n_{nx, ny, nz}, values_(static_cast<std::size_t>(nx) * ny * nz) {
    struct Ball {
      double x, y, z, r;
    };
    const Ball balls[] = {{0.45, 0.5, 0.5, 0.33}, {1.0, 0.35, 0.6, 0.22}, {1.5, 0.62, 0.42, 0.3},
                          {1.85, 0.2, 0.8, 0.15}, {0.9, 0.8, 0.2, 0.12}};
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const Vec3d p = node(i, j, k);
          double f = 1e30;
          for (const Ball& b : balls)
            f = std::min(f, std::sqrt((p.x - b.x) * (p.x - b.x) + (p.y - b.y) * (p.y - b.y) + (p.z - b.z) * (p.z - b.z)) / b.r);
          values_[index(i, j, k)] = static_cast<float>(f);
        }
  }

  int nodes(int axis) const { return n_[axis]; }
  Vec3d spacing() const { return {2.0 / (n_[0] - 1), 1.0 / (n_[1] - 1), 1.0 / (n_[2] - 1)}; }
  Vec3d node(int i, int j, int k) const {
    const Vec3d h = spacing();
    return {i * h.x, j * h.y, k * h.z};
  }
  std::size_t index(int i, int j, int k) const {
    return static_cast<std::size_t>(i) + static_cast<std::size_t>(n_[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(k));
  }
  std::vector<float>& values() { return values_; }
  NodeBox all() const { return {{0, 0, 0}, {n_[0] - 1, n_[1] - 1, n_[2] - 1}}; }

  /// A view of the block's nodes inside the global array (no copy).
  FieldView<float> view(const NodeBox& b, const std::string& name) const {
    const Dims3 dims{b.hi[0] - b.lo[0] + 1, b.hi[1] - b.lo[1] + 1, b.hi[2] - b.lo[2] + 1};
    const Strides3 strides{1, n_[0], static_cast<std::ptrdiff_t>(n_[0]) * n_[1]};
    return FieldView<float>(values_.data() + index(b.lo[0], b.lo[1], b.lo[2]), dims, node(b.lo[0], b.lo[1], b.lo[2]),
                            spacing(), FieldLayout{0, strides}, name);
  }

 private:
  int n_[3];
  std::vector<float> values_;
};

/// `parts` boxes from recursive halving of `box`, the split axis cycling
/// through the first `axes` axes (x, then y, then z); neighbours share the
/// nodes of their common face, as simulation subdomains do.
inline void kd_split(const NodeBox& box, int parts, int axes, int depth, std::vector<NodeBox>& out) {
  if (parts <= 1) {
    out.push_back(box);
    return;
  }
  const int axis = depth % axes;
  const int front = parts / 2;
  const int cells = box.hi[axis] - box.lo[axis];
  const int cut = box.lo[axis] + std::clamp(static_cast<int>(std::lround(static_cast<double>(cells) * front / parts)), 1, cells - 1);
  NodeBox a = box, b = box;
  a.hi[axis] = cut;
  b.lo[axis] = cut;
  kd_split(a, front, axes, depth + 1, out);
  kd_split(b, parts - front, axes, depth + 1, out);
}

inline std::vector<NodeBox> kd_split(const NodeBox& box, int parts, int axes) {
  std::vector<NodeBox> out;
  kd_split(box, parts, axes, 0, out);
  return out;
}

/// How the global blocks are dealt to ranks.
enum class Deal {
  one_box_per_rank,      ///< k-d split into `ranks` boxes, one each
  two_blocks_per_rank,   ///< as above, each rank box cut in two along z
  root_without_data,     ///< k-d split into ranks - 1 boxes for ranks 1.., rank 0 has none
  scattered,             ///< 2 * ranks boxes dealt round-robin (rank unions are not boxes)
};

/// Every block of the decomposition with the rank that holds it, in rank
/// order (so the single-process reference sees the same block sequence).
struct Decomposition {
  std::vector<NodeBox> boxes;
  std::vector<int> owner;
};

inline Decomposition decompose(const GlobalField& field, int ranks, int axes, Deal deal) {
  Decomposition d;
  const auto add = [&](const NodeBox& b, int r) {
    d.boxes.push_back(b);
    d.owner.push_back(r);
  };
  switch (deal) {
    case Deal::one_box_per_rank: {
      const auto boxes = kd_split(field.all(), ranks, axes);
      for (int r = 0; r < ranks; ++r) add(boxes[static_cast<std::size_t>(r)], r);
      break;
    }
    case Deal::two_blocks_per_rank: {
      const auto boxes = kd_split(field.all(), ranks, axes);
      for (int r = 0; r < ranks; ++r) {
        NodeBox a = boxes[static_cast<std::size_t>(r)], b = a;
        const int mid = (a.lo[2] + a.hi[2]) / 2;
        a.hi[2] = mid;
        b.lo[2] = mid;
        add(a, r);
        add(b, r);
      }
      break;
    }
    case Deal::root_without_data: {
      const int holders = std::max(1, ranks - 1);
      const auto boxes = kd_split(field.all(), holders, axes);
      for (int i = 0; i < holders; ++i) add(boxes[static_cast<std::size_t>(i)], ranks == 1 ? 0 : i + 1);
      break;
    }
    case Deal::scattered: {
      const auto boxes = kd_split(field.all(), 2 * ranks, axes);
      for (int r = 0; r < ranks; ++r)
        for (std::size_t i = static_cast<std::size_t>(r); i < boxes.size(); i += static_cast<std::size_t>(ranks))
          add(boxes[i], r);
      break;
    }
  }
  return d;
}

/// The blocks of `rank` (views into the global field).
inline std::vector<AnyField> blocks_of(const GlobalField& field, const Decomposition& d, int rank) {
  std::vector<AnyField> blocks;
  for (std::size_t i = 0; i < d.boxes.size(); ++i)
    if (d.owner[i] == rank) blocks.emplace_back(field.view(d.boxes[i], "block[" + std::to_string(i) + "]"));
  return blocks;
}

/// Every block, in rank order: the single-process reference's input.
inline std::vector<AnyField> all_blocks(const GlobalField& field, const Decomposition& d) {
  std::vector<AnyField> blocks;
  int ranks = 0;
  for (int r : d.owner) ranks = std::max(ranks, r + 1);
  for (int r = 0; r < ranks; ++r)
    for (AnyField& b : blocks_of(field, d, r)) blocks.push_back(std::move(b));
  return blocks;
}

/// Opaque surfaces (depth compositing) or two nested translucent shells
/// (ordered "over"), seen obliquely so that all three axes order the ranks.
inline Scene test_scene(bool translucent, int width, int height) {
  Scene s;
  s.width = width;
  s.height = height;
  if (translucent) {
    s.isosurfaces.push_back({0.8, {0.9f, 0.3f, 0.2f}, 0.45f});
    s.isosurfaces.push_back({1.0, {0.2f, 0.6f, 1.0f}, 0.6f});
  } else {
    s.isosurfaces.push_back({1.0, {1.0f, 0.8f, 0.3f}, 1.0f});
  }
  s.background = {0.1f, 0.1f, 0.15f};
  s.camera = Camera::perspective({2.9, 1.9, 2.7}, {1.0, 0.5, 0.5}, {0, 1, 0}, 32.0);
  s.options.threads = 1;
  return s;
}

/// Largest |difference| over RGBA and whether depths (finite or not) match bitwise.
struct ImageDifference {
  float max_rgba = 0;
  std::size_t rgba_mismatches = 0;
  std::size_t depth_mismatches = 0;
  bool same_size = true;
  bool bitwise() const { return same_size && rgba_mismatches == 0 && depth_mismatches == 0; }
};

inline ImageDifference compare_images(const Image& a, const Image& b) {
  ImageDifference d;
  if (a.width() != b.width() || a.height() != b.height()) {
    d.same_size = false;
    return d;
  }
  for (std::size_t i = 0; i < 4 * a.pixel_count(); ++i) {
    const float x = a.rgba()[i], y = b.rgba()[i];
    if (x != y) ++d.rgba_mismatches;
    d.max_rgba = std::max(d.max_rgba, std::fabs(x - y));
  }
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    if (!(a.depth()[i] == b.depth()[i])) ++d.depth_mismatches;
  return d;
}

inline const std::vector<CompositeStrategy>& every_strategy() {
  static const std::vector<CompositeStrategy> all{CompositeStrategy::binary_swap, CompositeStrategy::radix_k,
                                                  CompositeStrategy::direct_send};
  return all;
}

}  // namespace vismo::testing
