// visibility_order for the blocks of 1D, 2D and 3D Cartesian decompositions, checked by brute force:
// every ray from the eye through two blocks must meet first the block that comes first in the order.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "image_compare.hpp"
#include "spheres.hpp"
#include "vismo/camera.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/render.hpp"
#include "vismo/detail/visibility.hpp"

namespace {

using vismo::Box3;
using vismo::Camera;
using vismo::Vec3d;

// The blocks of a Cartesian decomposition of [0, 3] x [0, 2] x [0, 2.5] into counts[a] slabs per axis,
// at uneven random cut positions (equal slabs would hide mistakes that mix up axes).
std::vector<Box3> decomposition(int nx, int ny, int nz, std::mt19937& rng) {
  const double extent[3] = {3.0, 2.0, 2.5};
  const int counts[3] = {nx, ny, nz};
  std::vector<double> cuts[3];
  for (int a = 0; a < 3; ++a) {
    std::uniform_real_distribution<double> cut(0.0, extent[a]);
    cuts[a] = {0.0, extent[a]};
    for (int c = 1; c < counts[a]; ++c) cuts[a].push_back(cut(rng));
    std::sort(cuts[a].begin(), cuts[a].end());
  }
  std::vector<Box3> boxes;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        boxes.push_back(
            Box3{{cuts[0][i], cuts[1][j], cuts[2][k]}, {cuts[0][i + 1], cuts[1][j + 1], cuts[2][k + 1]}});
  return boxes;
}

Vec3d random_point_in(const Box3& box, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  return {box.lo.x + unit(rng) * (box.hi.x - box.lo.x), box.lo.y + unit(rng) * (box.hi.y - box.lo.y),
          box.lo.z + unit(rng) * (box.hi.z - box.lo.z)};
}

Vec3d random_direction(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return vismo::normalize(Vec3d{normal(rng), normal(rng), normal(rng)});
}

struct Checked {
  int rays_through_two = 0;
};

// For each pair of boxes, rays through random points of one box (from the eye, or along the view for
// orthographic cameras) that also meet the other must meet first the box placed first in `order`.
void expect_order_matches_rays(const std::vector<Box3>& boxes, const Camera& camera,
                               const std::vector<std::size_t>& order, std::mt19937& rng, Checked& checked) {
  ASSERT_EQ(order.size(), boxes.size());
  std::vector<std::size_t> position(boxes.size(), boxes.size());
  for (std::size_t p = 0; p < order.size(); ++p) {
    ASSERT_LT(order[p], boxes.size());
    ASSERT_EQ(position[order[p]], boxes.size()) << "block " << order[p] << " appears twice";
    position[order[p]] = p;
  }
  const bool ortho = camera.projection() == vismo::Projection::orthographic;
  constexpr int kSamplesPerBox = 6;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t j = 0; j < boxes.size(); ++j) {
      if (i == j) continue;
      for (int s = 0; s < kSamplesPerBox; ++s) {
        const Vec3d target = random_point_in(boxes[j], rng);
        vismo::Ray ray;
        if (ortho) {
          // Any origin on the ray's line far behind the boxes: a view ray of some pixel.
          ray = {target - camera.forward() * 100.0, camera.forward()};
        } else {
          if (vismo::length(target - camera.eye()) < 1e-9) continue;
          ray = {camera.eye(), vismo::normalize(target - camera.eye())};
        }
        double ti0, ti1, tj0, tj1;
        if (!vismo::detail::intersect_box(ray, boxes[i], ti0, ti1) || !vismo::detail::intersect_box(ray, boxes[j], tj0, tj1))
          continue;
        // Rays that enter both at one point (along a shared face or edge) do not order them.
        if (std::abs(ti0 - tj0) < 1e-9) continue;
        ++checked.rays_through_two;
        const std::size_t first = ti0 < tj0 ? i : j, second = ti0 < tj0 ? j : i;
        ASSERT_LT(position[first], position[second])
            << "a ray meets block " << first << " at t = " << std::min(ti0, tj0) << " before block " << second
            << " at t = " << std::max(ti0, tj0) << ", but the order puts it later";
      }
    }
  }
}

struct Layout {
  const char* name;
  int nx, ny, nz;
};
const Layout kLayouts[] = {{"1D 5x1x1", 5, 1, 1}, {"1D 1x1x4", 1, 1, 4}, {"2D 3x3x1", 3, 3, 1},
                           {"2D 1x4x2", 1, 4, 2}, {"3D 2x2x2", 2, 2, 2}, {"3D 3x2x3", 3, 2, 3}};

TEST(VisibilityOrder, PerspectiveFromRandomEyesMatchesBruteForce) {
  std::mt19937 rng(31337);
  std::uniform_real_distribution<double> coord(-4, 7);
  for (const Layout& layout : kLayouts) {
    SCOPED_TRACE(layout.name);
    const std::vector<Box3> boxes = decomposition(layout.nx, layout.ny, layout.nz, rng);
    Checked checked;
    for (int e = 0; e < 60; ++e) {
      // Eyes all around and inside the domain; a third of them inside a block.
      const Vec3d eye = e % 3 == 0 ? random_point_in(boxes[static_cast<std::size_t>(e) % boxes.size()], rng)
                                   : Vec3d{coord(rng), coord(rng), coord(rng)};
      const Camera camera = Camera::perspective(eye, eye + random_direction(rng), {0.3, 1, 0.2}, 60);
      SCOPED_TRACE("eye " + std::to_string(eye.x) + ", " + std::to_string(eye.y) + ", " +
                   std::to_string(eye.z));
      expect_order_matches_rays(boxes, camera, vismo::detail::visibility_order(boxes, camera), rng, checked);
      if (HasFatalFailure()) return;
    }
    EXPECT_GT(checked.rays_through_two, 500) << "too few rays met two blocks to test anything";
  }
}

TEST(VisibilityOrder, OrthographicFromRandomDirectionsMatchesBruteForce) {
  std::mt19937 rng(2718);
  std::uniform_real_distribution<double> coord(-4, 7);
  for (const Layout& layout : kLayouts) {
    SCOPED_TRACE(layout.name);
    const std::vector<Box3> boxes = decomposition(layout.nx, layout.ny, layout.nz, rng);
    Checked checked;
    for (int e = 0; e < 60; ++e) {
      Vec3d direction = random_direction(rng);
      // Some views along an axis or a diagonal of the grid, where face planes are edge-on.
      if (e < 6)
        direction = Vec3d{e % 3 == 0 ? 1.0 : 0.0, e % 3 == 1 ? 1.0 : 0.0, e % 3 == 2 ? 1.0 : 0.0} *
                    (e < 3 ? 1.0 : -1.0);
      if (e == 6) direction = vismo::normalize(Vec3d{1, -1, 1});
      const Vec3d up = std::abs(direction.y) > 0.9 ? Vec3d{1, 0, 0} : Vec3d{0, 1, 0};
      // The eye's position does not matter for parallel projection; some are inside the domain.
      const Vec3d eye{coord(rng), coord(rng), coord(rng)};
      const Camera along = Camera::from_basis(vismo::Projection::orthographic, eye, direction, up, 5.0);
      SCOPED_TRACE("direction " + std::to_string(direction.x) + ", " + std::to_string(direction.y) + ", " +
                   std::to_string(direction.z));
      expect_order_matches_rays(boxes, along, vismo::detail::visibility_order(boxes, along), rng, checked);
      if (HasFatalFailure()) return;
    }
    EXPECT_GT(checked.rays_through_two, 500) << "too few rays met two blocks to test anything";
  }
}

TEST(VisibilityOrder, EyeOnCutPlanesAndGridVerticesMatchesBruteForce) {
  // The eye in a separating plane makes box_order fall through to another axis (or to "no order").
  std::mt19937 rng(8);
  const std::vector<Box3> boxes = decomposition(3, 2, 3, rng);
  std::vector<Vec3d> eyes;
  for (const Box3& b : boxes) {
    eyes.push_back(b.lo);                                       // a grid vertex: up to 8 blocks meet there
    eyes.push_back({b.hi.x, 0.5 * (b.lo.y + b.hi.y), 9.0});     // on a cut plane in x, outside the domain
    eyes.push_back({b.lo.x, b.hi.y, 0.5 * (b.lo.z + b.hi.z)});  // on an edge of the grid
    eyes.push_back({-2.0, b.hi.y, b.lo.z});                     // on two cut planes, outside
  }
  Checked checked;
  for (const Vec3d& eye : eyes) {
    SCOPED_TRACE("eye " + std::to_string(eye.x) + ", " + std::to_string(eye.y) + ", " +
                 std::to_string(eye.z));
    const Camera camera = Camera::perspective(eye, eye + Vec3d{0.2, 0.1, -1}, {0, 1, 0}, 60);
    expect_order_matches_rays(boxes, camera, vismo::detail::visibility_order(boxes, camera), rng, checked);
    if (HasFatalFailure()) return;
  }
  EXPECT_GT(checked.rays_through_two, 1000);
}

TEST(VisibilityOrder, SingleBlockAndEmptyList) {
  const Camera camera = Camera::perspective({0, 0, 5}, {0, 0, 0}, {0, 1, 0}, 30);
  EXPECT_TRUE(vismo::detail::visibility_order({}, camera).empty());
  EXPECT_EQ(vismo::detail::visibility_order({Box3{{0, 0, 0}, {1, 1, 1}}}, camera), (std::vector<std::size_t>{0}));
}

TEST(VisibilityOrder, TwoBlocksSwapWhenTheEyeCrossesTheSharedFace) {
  const std::vector<Box3> boxes{Box3{{0, 0, 0}, {1, 1, 1}}, Box3{{1, 0, 0}, {2, 1, 1}}};
  const Camera left = Camera::perspective({-3, 0.5, 0.5}, {1, 0.5, 0.5}, {0, 1, 0}, 30);
  const Camera right = Camera::perspective({5, 0.5, 0.5}, {1, 0.5, 0.5}, {0, 1, 0}, 30);
  EXPECT_EQ(vismo::detail::visibility_order(boxes, left), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(vismo::detail::visibility_order(boxes, right), (std::vector<std::size_t>{1, 0}));
  // Just across the face, inside the right block, looking away from the left one: still right first.
  const Camera inside = Camera::perspective({1.001, 0.5, 0.5}, {5, 0.5, 0.5}, {0, 1, 0}, 30);
  EXPECT_EQ(vismo::detail::visibility_order(boxes, inside), (std::vector<std::size_t>{1, 0}));
  // Orthographic: only the view direction decides, not where the eye is.
  const Camera ortho = Camera::orthographic({10, 0.5, 0.5}, {11, 0.5, 0.5}, {0, 1, 0}, 2);
  EXPECT_EQ(vismo::detail::visibility_order(boxes, ortho), (std::vector<std::size_t>{0, 1}));
}

TEST(VisibilityOrder, BlocksOfA3DDecompositionRenderLikeOneBlock) {
  // End to end: the same nodes as one block, and as 3x2x3 views into it sharing their faces. Blocks are
  // blended front to back in visibility order and rays skip pixels that blocks in front made opaque, so
  // a wrong order hides near surfaces behind far ones. Splitting rays at block faces only moves samples,
  // which shifts refined hits by a small fraction of a voxel and may flip a few grazing pixels. Measured
  // over these 12 views: at most 0.3% of hit pixels flip coverage and 0.12% move by more than a voxel;
  // with the order bug fixed in box_order() 28-56% of the hit pixels of some views showed a far surface.
  vismo::spheres::Params p;
  p.P = 1;
  p.n = 49;
  p.K = 2;
  p.s = 0.8;
  const std::vector<float> values = vismo::spheres::make_subdomain(p);
  const double h = p.spacing();
  const vismo::FieldView<float> whole(values.data(), {p.n, p.n, p.n}, {0, 0, 0}, {h, h, h});
  // Node ranges per axis; neighbours share the node on their common face.
  const std::vector<std::int64_t> cuts[3] = {{0, 16, 30, 48}, {0, 21, 48}, {0, 12, 33, 48}};
  std::vector<vismo::AnyField> blocks;
  for (std::size_t k = 0; k + 1 < cuts[2].size(); ++k)
    for (std::size_t j = 0; j + 1 < cuts[1].size(); ++j)
      for (std::size_t i = 0; i + 1 < cuts[0].size(); ++i) {
        const std::int64_t i0 = cuts[0][i], j0 = cuts[1][j], k0 = cuts[2][k];
        const vismo::Dims3 dims{cuts[0][i + 1] - i0 + 1, cuts[1][j + 1] - j0 + 1, cuts[2][k + 1] - k0 + 1};
        blocks.emplace_back(vismo::FieldView<float>(
            &values[static_cast<std::size_t>(whole.offset(i0, j0, k0))], dims, {i0 * h, j0 * h, k0 * h},
            {h, h, h}, vismo::FieldLayout{0, whole.strides()}));
      }
  std::mt19937 rng(77);
  std::uniform_real_distribution<double> coord(-1.0, 1.0);
  const Vec3d centre{0.5, 0.45, 0.55};
  for (int view = 0; view < 12; ++view) {
    // Eyes inside the domain (among the spheres) and around it, looking at its centre.
    const Vec3d eye = view % 2 == 0 ? centre + Vec3d{coord(rng), coord(rng), coord(rng)} * 0.3
                                    : centre + random_direction(rng) * 1.3;
    SCOPED_TRACE("eye " + std::to_string(eye.x) + ", " + std::to_string(eye.y) + ", " +
                 std::to_string(eye.z));
    vismo::Scene scene;
    scene.isosurfaces.push_back({1.0});
    scene.width = 96;
    scene.height = 64;
    scene.camera = Camera::perspective(eye, centre, {0, 1, 0}, 70);
    scene.options.threads = 1;
    const vismo::Image one = vismo::render_blocks({vismo::AnyField{whole}}, scene).image;
    const vismo::Image many = vismo::render_blocks(blocks, scene).image;
    const std::size_t hits = vismo_test::hit_pixels(one);
    ASSERT_GT(hits, one.pixel_count() / 20);
    const vismo_test::ImageDiff d = vismo_test::diff_images(one, many);
    std::size_t far_off = 0;  // pixels whose depth moved by more than a voxel: a different surface
    for (std::size_t px = 0; px < one.pixel_count(); ++px)
      if (std::isfinite(one.depth()[px]) && std::isfinite(many.depth()[px]) &&
          std::abs(one.depth()[px] - many.depth()[px]) > h)
        ++far_off;
    EXPECT_LE(d.coverage_pixels, hits / 100) << vismo_test::describe(d, one.width());
    EXPECT_LE(far_off, hits / 100) << vismo_test::describe(d, one.width());
  }
}

}  // namespace
