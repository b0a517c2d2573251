// Images of disjoint-ownership decompositions (ghost layers, uneven splits
// along one, two and three axes, periodic axes, cell-centred values) against
// the one-process image of the assembled grid, the band of pixels whose rays
// cross a block boundary checked on its own. Every block renders in this
// process, as each rank renders its own; compositing those layers across
// ranks equals render_blocks bitwise (tests/mpi).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "decomposition_fixture.hpp"
#include "mpi/distributed_fixture.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/trilinear.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"

namespace {

using namespace vismo;
using vismo::testing::BlockShape;
using vismo::testing::DecomposedField;
using vismo::testing::even_cuts;

constexpr int kWidth = 96, kHeight = 64;

struct Layout {
  std::string name;
  std::array<int, 3> nodes;
  std::array<int, 3> parts;
  int ghost_lo, ghost_hi;
  bool periodic_x;
};

// 2, 3, 4 and 8 blocks; 1-D, 2-D and 3-D; uneven splits (37 over 3,
// 25 over 2); ghost 1, 2 and asymmetric; periodic along x or not.
const std::vector<Layout>& layouts() {
  static const std::vector<Layout> all{
      {"1-D x2 ghost 1", {33, 25, 25}, {2, 1, 1}, 1, 1, false},
      {"1-D x3 uneven ghost 2", {37, 25, 25}, {3, 1, 1}, 2, 2, false},
      {"1-D x4 ghost 1/2", {33, 25, 25}, {4, 1, 1}, 1, 2, false},
      {"1-D x8 ghost 2 periodic", {40, 24, 24}, {8, 1, 1}, 2, 2, true},
      {"2-D 2x2 uneven ghost 2/1", {33, 25, 25}, {2, 2, 1}, 2, 1, false},
      {"2-D 3x2 ghost 2 periodic", {37, 25, 25}, {3, 2, 1}, 2, 2, true},
      {"3-D 2x2x2 ghost 1 periodic", {33, 25, 25}, {2, 2, 2}, 1, 1, true},
      {"3-D 2x2x2 ghost 2", {33, 25, 25}, {2, 2, 2}, 2, 2, false},
  };
  return all;
}

DecomposedField make_field(const Layout& l, Centring centring = Centring::node) {
  BlockShape shape;
  for (int a = 0; a < 3; ++a) {
    shape.cuts[static_cast<std::size_t>(a)] = even_cuts(l.nodes[static_cast<std::size_t>(a)], l.parts[static_cast<std::size_t>(a)]);
    shape.ghosts.lo[a] = l.ghost_lo;
    shape.ghosts.hi[a] = l.ghost_hi;
  }
  shape.periodic = {l.periodic_x, false, false};
  shape.centring = centring;
  return DecomposedField(l.nodes, shape);
}

// Layers before the background goes under them, so that coverage (alpha)
// shows where a cell is missing.
vismo::testing::SeamDifference compare(const DecomposedField& f, const Scene& scene) {
  const Image whole = render_local({f.reference()}, scene).image;
  const Image split = render_local(f.blocks(), scene).image;
  const auto band = vismo::testing::crossing_band(*scene.camera, kWidth, kHeight, f.block_boxes());
  return vismo::testing::seam_difference(split, whole, band);
}

std::string describe(const vismo::testing::SeamDifference& d) {
  return std::to_string(d.differing) + " of " + std::to_string(d.pixels) + " pixels differ (max " +
         std::to_string(d.max_levels) + "/255), " + std::to_string(d.band_differing) + " of " +
         std::to_string(d.band_pixels) + " in the crossing band (max " + std::to_string(d.band_max_levels) +
         "/255), outside it max " + std::to_string(d.rest_max_levels) + "/255, coverage differs at " + std::to_string(d.coverage);
}

Scene slice_scene() {
  Scene s = vismo::testing::test_scene(false, kWidth, kHeight);
  s.isosurfaces.clear();
  s.slices.push_back({Plane{{1.0, 0.5, 0.5}, {0.3, 1.0, 0.6}}, "", Colormap::named("viridis"), ValueRange{0.0, 3.0}});
  return s;
}

Scene volume_scene(vismo::VolumeIntegration integration = vismo::VolumeIntegration::trapezoid) {
  Scene s = vismo::testing::test_scene(false, kWidth, kHeight);
  s.isosurfaces.clear();
  s.volume = Volume{"", TransferFunction::gaussian(1.0, 0.15, 6.0, Colormap::named("viridis"), 0.0, 2.0), false};
  // The bounds below were measured at one voxel (the default, set here so
  // they stay tied to it): on this small grid the bump is a few voxels
  // wide, and at a volume step of 4 the step that straddles a block face,
  // integrated as two pieces, differs from the assembled grid's one by up
  // to 73/255.
  // And with the trapezoidal rule, which they were measured with; the
  // pre-integrated volume has its own bounds below.
  s.options.volume_step = 1.0f;
  s.options.volume_integration = integration;
  return s;
}

// Node-centred values, and cell-centred ones (samples at the cell centres,
// the assembled grid's too): every test below runs both.
constexpr Centring kCentrings[] = {Centring::node, Centring::cell};

std::string name_of(const Layout& l, Centring c) {
  return l.name + (c == Centring::cell ? " cell-centred" : " node-centred");
}

// No block leaves a slab, strip or cross uncovered: every pixel the
// assembled grid covers, the blocks cover, and no other.
TEST(DisjointDecomposition, CoversWhatTheAssembledGridCoversForEveryScene) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      for (const Scene& s : {vismo::testing::test_scene(false, kWidth, kHeight),
                             vismo::testing::test_scene(true, kWidth, kHeight), slice_scene(), volume_scene()}) {
        const auto d = compare(f, s);
        EXPECT_GT(d.band_pixels, 100u) << name_of(l, c);
        EXPECT_EQ(d.coverage, 0u) << name_of(l, c) << ": " << describe(d);
      }
    }
}

// Opaque slices sample one point per pixel: the same nodes and weights, so
// the same colour wherever the block boundary runs.
TEST(DisjointDecomposition, SlicesMatchTheAssembledGridBitwise) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const auto d = compare(make_field(l, c), slice_scene());
      EXPECT_GT(d.band_pixels, 100u) << name_of(l, c);
      EXPECT_EQ(d.differing, 0u) << name_of(l, c) << ": " << describe(d);
    }
}

// What cell-centred blocks draw, from the geometry alone: the slice is
// covered where it lies between the first and the last cell centre along
// every axis (on a periodic axis up to the wrap cell's far end, the first
// centre one period on), and not in the outer half-cell at a non-periodic
// domain face. Pixels within a hundredth of a cell of that edge are left
// out (rounding decides them).
TEST(DisjointDecomposition, CellCentredBlocksDrawBetweenTheOuterCellCentres) {
  const Scene scene = slice_scene();
  const Slice& slice = scene.slices.front();
  for (const Layout& l : layouts()) {
    const DecomposedField f = make_field(l, Centring::cell);
    const Image split = render_local(f.blocks(), scene).image;
    std::size_t wrong = 0, half_cell = 0;
    for (int y = 0; y < kHeight; ++y)
      for (int x = 0; x < kWidth; ++x) {
        const Ray ray = scene.camera->ray(x + 0.5, y + 0.5, kWidth, kHeight);
        const Vec3d n = slice.plane.normal;
        const double t = dot(slice.plane.point - ray.origin, n) / dot(ray.direction, n);
        const Vec3d p = ray.origin + ray.direction * t;
        bool inside = true, near_edge = false, in_nodes = true;
        for (int a = 0; a < 3; ++a) {
          const double h = f.spacing(a);
          const double lo = 0.5 * h, hi = (f.nodes(a) - 0.5 + (a == 0 && l.periodic_x ? 1.0 : 0.0)) * h;
          inside = inside && p[a] >= lo && p[a] <= hi;
          near_edge = near_edge || std::fabs(p[a] - lo) < 0.01 * h || std::fabs(p[a] - hi) < 0.01 * h;
          in_nodes = in_nodes && p[a] >= 0.0 && p[a] <= hi + 0.5 * h;
        }
        if (near_edge) continue;
        const bool covered = vismo::testing::to_8bit(split.rgba()[4 * (static_cast<std::size_t>(y) * kWidth + x) + 3]) > 0;
        wrong += covered != inside ? 1 : 0;
        half_cell += in_nodes && !inside ? 1 : 0;
      }
    EXPECT_GT(half_cell, 10u) << l.name << ": the slice must cross the outer half-cells";
    EXPECT_EQ(wrong, 0u) << l.name;
  }
}

// What a march shared by every block would rest on: a point given in
// global grid units, minus the block's integer node offset, is exact, and
// the block's trilinear sample there is bitwise the assembled grid's, at
// every point the block can sample (its ghost layers included).
TEST(DisjointDecomposition, GlobalPointMinusNodeOffsetSamplesTheAssembledGridBitwise) {
  using Scalar = vismo::detail::ScalarLaneOps;
  std::mt19937 random(19);
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      const auto whole = vismo::detail::make_grid_access(std::get<FieldView<float>>(f.reference()));
      std::size_t points = 0, inexact = 0, differing = 0;
      for (const AnyField& any : f.blocks()) {
        const auto& block = std::get<FieldView<float>>(any);
        const auto g = vismo::detail::make_grid_access(block);
        float offset[3], lo[3], hi[3];
        for (int a = 0; a < 3; ++a) {
          offset[a] = static_cast<float>(block.placement()->offset[a]);
          lo[a] = offset[a] + g.cell_lo[a];
          hi[a] = offset[a] + g.cell_hi[a] + 1.0f;
        }
        for (int k = 0; k < 2000; ++k) {
          float global[3], local[3];
          for (int a = 0; a < 3; ++a) {
            global[a] = std::uniform_real_distribution<float>(lo[a], hi[a])(random);
            local[a] = global[a] - offset[a];
            inexact += local[a] + offset[a] != global[a] ? 1 : 0;
          }
          // On an axis that wraps, the assembled grid's wrap cell is its ghost cell past the last node.
          const float want = vismo::detail::kernels::trilinear<Scalar>(whole, global[0], global[1], global[2]);
          const float got = vismo::detail::kernels::trilinear<Scalar>(g, local[0], local[1], local[2]);
          differing += std::memcmp(&want, &got, sizeof want) != 0 ? 1 : 0;
          ++points;
        }
      }
      EXPECT_EQ(inexact, 0u) << name_of(l, c);
      EXPECT_EQ(differing, 0u) << name_of(l, c) << ": of " << points;
    }
}

// Hits solved in double (HitArithmetic::float64) do not depend on where a
// block's march starts; with two high ghost layers the central normals of
// the gap cell read the nodes the assembled grid reads. Measured: at most
// one pixel in a thousand of the crossing band differs (a grazing ray whose
// float march finds the crossing in a different step), none outside it.
TEST(DisjointDecomposition, SolvedOpaqueHitsWithTwoGhostLayersMatchWithinOneLevel) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      if (l.ghost_hi < 2 || l.periodic_x) continue;
      Scene s = vismo::testing::test_scene(false, kWidth, kHeight);
      s.options.hit_arithmetic = HitArithmetic::float64;
      const auto d = compare(make_field(l, c), s);
      EXPECT_LE(d.band_differing, d.band_pixels / 1000) << name_of(l, c) << ": " << describe(d);
      EXPECT_EQ(d.differing - d.band_differing, 0u) << name_of(l, c) << ": " << describe(d);
    }
}

// Isosurface scenes of placed blocks (and of the assembled grid, whose
// placement covers it) march the global lattice (global_frame.hpp): every
// block samples a ray at the same points with the same float operations,
// marches the step that straddles its face whole, and keeps the hits its
// half-open region holds. With two high ghost layers (the samples of a
// straddling step, and the gap cell's central normals) opaque and
// translucent isosurfaces are those of the assembled grid, in the crossing
// band and outside it; opaque ones bit for bit, colour and depth.
// (Without the near-miss checks of HitCorrection::quadratic: see below.)
TEST(DisjointDecomposition, LatticeMarchedIsosurfacesWithTwoHighGhostLayersMatchTheAssembledGrid) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      if (l.ghost_hi < 2) continue;
      const DecomposedField f = make_field(l, c);
      for (const bool translucent : {false, true}) {
        Scene s = vismo::testing::test_scene(translucent, kWidth, kHeight);
        s.options.hit_correction = HitCorrection::none;
        const auto d = compare(f, s);
        EXPECT_GT(d.band_pixels, 100u) << name_of(l, c);
        EXPECT_EQ(d.differing, 0u) << name_of(l, c) << (translucent ? " translucent: " : " opaque: ") << describe(d);
        if (translucent) continue;
        const auto bits = vismo::testing::compare_images(render_local(f.blocks(), s).image,
                                                         render_local({f.reference()}, s).image);
        EXPECT_TRUE(bits.bitwise()) << name_of(l, c) << ": " << bits.rgba_mismatches << " channels, "
                                    << bits.depth_mismatches << " depths differ";
      }
    }
}

// The near-miss checks of HitCorrection::quadratic (the default) are not
// yet the assembled grid's: their margin is each block's own bound of the
// correction over its active cells, and a check needs the sample before
// it in the same run, whose runs differ between blocks. Measured on the
// layouts with two high ghost layers: at most 3 pixels of an image, a
// grazing ray's silhouette pixel, up to 17/255.
TEST(DisjointDecomposition, NearMissChecksOfOpaqueIsosurfacesStayWithinMeasuredBounds) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      if (l.ghost_hi < 2) continue;
      const auto d = compare(make_field(l, c), vismo::testing::test_scene(false, kWidth, kHeight));
      EXPECT_LE(d.differing, 4u) << name_of(l, c) << ": " << describe(d);
      EXPECT_LE(d.max_levels, 24) << name_of(l, c) << ": " << describe(d);
    }
}

// What the lattice march cannot make equal, measured, the band and the
// rest each on its own, so that a seam (a missing or doubled cell:
// 100-235/255 over hundreds of pixels) cannot hide in either: one high
// ghost layer leaves the straddling step's far sample and the gap cell's
// normals one-sided (opaque: up to 11 % of the band); the near-miss checks
// above (translucent scenes meet many grazing levels: up to 27 % of the
// band, up to 61/255); volumes, which march in each block's own frame and
// integrate the step that straddles a block face as two pieces.
TEST(DisjointDecomposition, FloatMarchedScenesStayWithinMeasuredBounds) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      const auto opaque = compare(f, vismo::testing::test_scene(false, kWidth, kHeight));
      EXPECT_LE(opaque.band_differing, opaque.band_pixels / 8) << name_of(l, c) << ": " << describe(opaque);
      EXPECT_LE(opaque.differing - opaque.band_differing, 4u) << name_of(l, c) << ": " << describe(opaque);  // measured: 2
      const auto translucent = compare(f, vismo::testing::test_scene(true, kWidth, kHeight));
      EXPECT_LE(translucent.band_differing, translucent.band_pixels / 2) << name_of(l, c) << ": " << describe(translucent);
      EXPECT_LE(translucent.differing - translucent.band_differing, (translucent.pixels - translucent.band_pixels) / 16)
          << name_of(l, c) << ": " << describe(translucent);
      // Volumes: outside the band every ray samples the same points as in
      // the assembled grid (the sampling lattice is the ray's distance from
      // the eye); in it, the step that straddles a block face is integrated
      // as two pieces, one per block (measured: up to 5/255).
      const auto volume = compare(f, volume_scene());
      EXPECT_EQ(volume.differing, volume.band_differing) << name_of(l, c) << ": " << describe(volume);
      EXPECT_LE(volume.band_max_levels, 6) << name_of(l, c) << ": " << describe(volume);
      EXPECT_LE(volume.band_differing, volume.band_pixels / 4) << name_of(l, c) << ": " << describe(volume);
      // Pre-integrated: each segment is cut at its middle and read from the
      // tables between its samples, so a segment that a block face or a
      // skipped macro cell cuts differently can absorb a trace where the
      // assembled grid's does not, a pixel or two away from the crossing
      // band (measured: at most 1 pixel outside it, 2 of coverage, 2/255).
      const auto preintegrated = compare(f, volume_scene(vismo::VolumeIntegration::preintegrated));
      EXPECT_LE(preintegrated.differing - preintegrated.band_differing, 2u) << name_of(l, c) << ": " << describe(preintegrated);
      EXPECT_LE(preintegrated.coverage, 4u) << name_of(l, c) << ": " << describe(preintegrated);
      EXPECT_LE(preintegrated.band_max_levels, 6) << name_of(l, c) << ": " << describe(preintegrated);
      EXPECT_LE(preintegrated.band_differing, preintegrated.band_pixels / 4) << name_of(l, c) << ": " << describe(preintegrated);
      std::printf("%s: opaque %s; translucent %s; volume %s\n", name_of(l, c).c_str(), describe(opaque).c_str(),
                  describe(translucent).c_str(), describe(volume).c_str());
    }
}

}  // namespace
