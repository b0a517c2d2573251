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
#include "frame/ghost_layers.hpp"
#include "frame/placed_second.hpp"
#include "image_compare.hpp"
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
// 25 over 2); ghost 1, 2 and asymmetric; periodic along x or not. A block
// with fewer than two layers on a side facing a neighbour renders with the
// layers it lacks fetched from the blocks that own those nodes
// (RenderOptions::fetch_ghost_layers, the default), so the tests of two
// ghost layers below run every layout; the "WithoutFetchedLayers" tests
// measure the caller's arrays as they are.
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
  const auto band = vismo::testing::crossing_band(*scene.camera, scene.width, scene.height, f.block_boxes());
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

// The volume with a translucent isosurface of its field and a translucent
// slice through it: a mixed scene, marched segment by segment.
Scene mixed_scene(vismo::VolumeIntegration integration = vismo::VolumeIntegration::trapezoid) {
  Scene s = volume_scene(integration);
  s.isosurfaces.push_back({0.8, {0.9f, 0.3f, 0.2f}, 0.45f});
  s.slices.push_back({Plane{{1.0, 0.5, 0.5}, {0.3, 1.0, 0.6}}, "", Colormap::named("viridis"), ValueRange{0.0, 3.0}});
  s.slices.back().opacity = 0.4f;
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
      if (l.periodic_x) continue;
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

// Completing the blocks' ghost layers (RenderOptions::fetch_ghost_layers):
// each block lacking layers on a side that faces a neighbour or a periodic
// wrap is re-held with kCompletedGhostLayers there, and every node it then
// reads is the assembled grid's node at that global index (across the
// periodic wrap: the node it wraps to), bit for bit.
TEST(DisjointDecomposition, CompletedGhostLayersHoldTheAssembledGridsNodes) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      const std::vector<FieldSet> sets = one_field_per_block(f.blocks());
      const vismo::detail::CompletedBlocks done = vismo::detail::complete_ghost_layers(sets, {""}, 1);
      const auto& whole = std::get<FieldView<float>>(f.reference());
      std::uint64_t checked = 0;
      for (std::size_t b = 0; b < sets.size(); ++b) {
        const auto& before = std::get<FieldView<float>>(sets[b][0]);
        const auto& after = std::get<FieldView<float>>(done.blocks[b][0]);
        const GridPlacement& p = *after.placement();
        for (int a = 0; a < 3; ++a) {
          const bool below = p.periodic[a] || p.offset[a] > 0;
          const bool above = p.periodic[a] || p.offset[a] + after.owned_dims()[a] < p.global[a];
          EXPECT_EQ(after.ghost_below(a), below ? std::max(2, before.ghost_below(a)) : before.ghost_below(a))
              << name_of(l, c) << " block " << b << " axis " << a;
          EXPECT_EQ(after.ghost_above(a) + after.dims()[a] - after.owned_dims()[a],
                    above ? std::max<std::int64_t>(2, before.ghost_above(a) + before.dims()[a] - before.owned_dims()[a])
                          : before.ghost_above(a) + before.dims()[a] - before.owned_dims()[a])
              << name_of(l, c) << " block " << b << " axis " << a;
        }
        for (std::int64_t k = -after.ghost_below(2); k < after.dims().z + after.ghost_above(2); ++k)
          for (std::int64_t j = -after.ghost_below(1); j < after.dims().y + after.ghost_above(1); ++j)
            for (std::int64_t i = -after.ghost_below(0); i < after.dims().x + after.ghost_above(0); ++i) {
              std::int64_t g[3] = {i + p.offset.x, j + p.offset.y, k + p.offset.z};
              bool inside = true;
              for (int a = 0; a < 3; ++a) {
                if (p.periodic[a]) g[a] = (g[a] % p.global[a] + p.global[a]) % p.global[a];
                inside = inside && g[a] >= 0 && g[a] < p.global[a];
              }
              const bool held = i >= -before.ghost_below(0) && i < before.dims().x + before.ghost_above(0) &&
                                j >= -before.ghost_below(1) && j < before.dims().y + before.ghost_above(1) &&
                                k >= -before.ghost_below(2) && k < before.dims().z + before.ghost_above(2);
              if (held) {  // the caller's own values stay
                ASSERT_EQ(after(i, j, k), before(i, j, k)) << name_of(l, c) << " block " << b;
              } else if (inside) {
                ASSERT_EQ(after(i, j, k), whole(g[0], g[1], g[2]))
                    << name_of(l, c) << " block " << b << " node " << i << ", " << j << ", " << k;
                ++checked;
              }
            }
      }
      const bool lacks = l.ghost_lo < 2 || l.ghost_hi < 2;
      EXPECT_EQ(done.fetched_nodes > 0, lacks) << name_of(l, c);
      EXPECT_EQ(checked > 0, lacks) << name_of(l, c);
    }
}

// Double fields: the copy takes a neighbour's values with all their bits
// (each node here holds a double no float can hold).
TEST(DisjointDecomposition, CompletedGhostLayersOfDoubleFieldsKeepTheirBits) {
  const Layout& l = layouts()[6];  // 3-D 2x2x2, ghost 1, periodic along x
  const DecomposedField f = make_field(l);
  const auto& whole = std::get<FieldView<float>>(f.reference());
  const auto value_at = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::int64_t period = f.nodes(0);
    const std::int64_t gx = (x % period + period) % period;
    return static_cast<double>(whole(gx, y, z)) + 1e-9 * static_cast<double>(gx + 97 * y + 9973 * z);
  };
  std::vector<std::vector<double>> arrays;
  std::vector<FieldSet> sets;
  for (const AnyField& block : f.blocks()) {
    const auto& v = std::get<FieldView<float>>(block);
    const GridPlacement& p = *v.placement();
    GhostWidths ghosts;
    Dims3 alloc;
    std::int64_t* extent[3] = {&alloc.x, &alloc.y, &alloc.z};
    for (int a = 0; a < 3; ++a) {
      ghosts.lo[a] = v.ghost_below(a);
      ghosts.hi[a] = static_cast<int>(v.dims()[a] - v.owned_dims()[a]) + v.ghost_above(a);
      *extent[a] = ghosts.lo[a] + v.owned_dims()[a] + ghosts.hi[a];
    }
    std::vector<double>& values = arrays.emplace_back();
    for (std::int64_t k = -ghosts.lo[2]; k < v.owned_dims().z + ghosts.hi[2]; ++k)
      for (std::int64_t j = -ghosts.lo[1]; j < v.owned_dims().y + ghosts.hi[1]; ++j)
        for (std::int64_t i = -ghosts.lo[0]; i < v.owned_dims().x + ghosts.hi[0]; ++i)
          values.push_back(value_at(i + p.offset.x, j + p.offset.y, k + p.offset.z));
    FieldLayout layout;
    layout.ghosts = ghosts;
    layout.allocated = alloc;
    layout.placement = p;
    sets.push_back({FieldView<double>(values.data(), v.owned_dims(), v.origin(), v.spacing(), layout, "d")});
  }
  const vismo::detail::CompletedBlocks done = vismo::detail::complete_ghost_layers(sets, {""}, 2);
  EXPECT_GT(done.fetched_nodes, 0u);
  std::uint64_t checked = 0;
  for (const FieldSet& set : done.blocks) {
    const auto& v = std::get<FieldView<double>>(set[0]);
    const GridPlacement& p = *v.placement();
    for (std::int64_t k = -v.ghost_below(2); k < v.dims().z + v.ghost_above(2); ++k)
      for (std::int64_t j = -v.ghost_below(1); j < v.dims().y + v.ghost_above(1); ++j)
        for (std::int64_t i = -v.ghost_below(0); i < v.dims().x + v.ghost_above(0); ++i) {
          const std::int64_t y = j + p.offset.y, z = k + p.offset.z;
          if (y < 0 || y >= p.global.y || z < 0 || z >= p.global.z) continue;
          ASSERT_EQ(v(i, j, k), value_at(i + p.offset.x, y, z)) << "node " << i << ", " << j << ", " << k;
          ++checked;
        }
  }
  EXPECT_GT(checked, 0u);
}

// The largest second differences at the corners of the cells holding a
// level (each block's own, in the macro cells its survey marks), over the
// blocks, are the assembled grid's bit for bit wherever the blocks keep
// one low and two high ghost layers (held, or fetched as a frame fetches
// them: every layout here): each cell rendered by one block, its corners'
// neighbours read from the ghost layers or across the periodic wrap.
std::array<float, 3> level_cell_second(const AnyField& field, const float* levels, int count) {
  const auto& view = std::get<FieldView<float>>(field);
  vismo::detail::CellMarks marks;
  const vismo::detail::BlockTable table = vismo::detail::survey_active_cells(view, 4, levels, count, marks, nullptr);
  return vismo::detail::level_cell_second_differences(view, table, marks, levels, count, 2);
}

TEST(DisjointDecomposition, LevelCellSecondDifferencesOverTheBlocksAreTheAssembledGrids) {
  const float levels[] = {0.8f, 1.0f, 1.3f};
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      const auto completed = [](const std::vector<AnyField>& blocks) {
        return vismo::detail::complete_ghost_layers(one_field_per_block(blocks), {""}, 1);
      };
      const vismo::detail::CompletedBlocks reference = completed({f.reference()}), split = completed(f.blocks());
      const std::array<float, 3> whole = level_cell_second(reference.blocks[0][0], levels, 3);
      std::array<float, 3> blocks{0.0f, 0.0f, 0.0f};
      for (const FieldSet& b : split.blocks) {
        const std::array<float, 3> mine = level_cell_second(b[0], levels, 3);
        for (std::size_t a = 0; a < 3; ++a) blocks[a] = std::max(blocks[a], mine[a]);
      }
      for (std::size_t a = 0; a < 3; ++a) {
        EXPECT_GT(whole[a], 0.0f) << name_of(l, c) << " axis " << a;
        EXPECT_EQ(std::memcmp(&blocks[a], &whole[a], sizeof(float)), 0)
            << name_of(l, c) << " axis " << a << ": blocks " << blocks[a] << ", assembled " << whole[a];
      }
    }
}

// The near-miss checks of HitCorrection::quadratic (the default) take one
// margin in every block of a frame (the owned second differences over all
// of them), and every macro cell within it of a level is marched: outside
// the crossing band the image is the assembled grid's bit for bit. In the
// band a check's window (kGrazeReach voxels either side of its sample) can
// reach past a block face, where the block owning the graze has not
// marched the check. Measured over every layout (two layers held or
// fetched): one pixel of the band, up to 16/255 (3-D 2x2x2).
TEST(DisjointDecomposition, NearMissChecksOfOpaqueIsosurfacesStayWithinMeasuredBounds) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      const Scene s = vismo::testing::test_scene(false, kWidth, kHeight);
      const auto d = compare(f, s);
      EXPECT_LE(d.band_differing, 2u) << name_of(l, c) << ": " << describe(d);
      EXPECT_LE(d.max_levels, 20) << name_of(l, c) << ": " << describe(d);
      EXPECT_EQ(d.differing, d.band_differing) << name_of(l, c) << ": " << describe(d);
      // Bit for bit, colour and depth, outside the band.
      const auto band = vismo::testing::crossing_band(*s.camera, s.width, s.height, f.block_boxes());
      const Image split = render_local(f.blocks(), s).image, whole = render_local({f.reference()}, s).image;
      std::size_t outside = 0, differing = 0;
      for (std::size_t p = 0; p < whole.pixel_count(); ++p) {
        if (band[p]) continue;
        ++outside;
        const bool rgba = std::memcmp(split.rgba() + 4 * p, whole.rgba() + 4 * p, 4 * sizeof(float)) == 0;
        const bool depth = std::memcmp(split.depth() + p, whole.depth() + p, sizeof(float)) == 0;
        differing += rgba && depth ? 0 : 1;
      }
      EXPECT_GT(outside, 1000u) << name_of(l, c);
      EXPECT_EQ(differing, 0u) << name_of(l, c) << ": of " << outside << " pixels outside the band";
    }
}

// What the lattice march cannot make equal without the ghost layers a
// block lacks (RenderOptions::fetch_ghost_layers off: the caller's arrays
// in place), measured, the band and the rest each on its own, so that a
// seam (a missing or doubled cell: 100-235/255 over hundreds of pixels)
// cannot hide in either: one high ghost layer leaves the straddling step's
// far sample and the gap cell's normals one-sided (opaque: up to 11 % of
// the band); the near-miss checks (translucent scenes meet many grazing
// levels: up to 16 % of the band, up to 61/255). Outside the band every
// layout is the assembled grid's.
// (Volumes march the lattice too: LatticeMarchedVolumesMatchTheAssembledGrid.)
TEST(DisjointDecomposition, FloatMarchedScenesWithoutFetchedLayersStayWithinMeasuredBounds) {
  std::size_t one_sided = 0;  // band pixels of the layouts with one high ghost layer
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      Scene opaque_scene = vismo::testing::test_scene(false, kWidth, kHeight);
      Scene translucent_scene = vismo::testing::test_scene(true, kWidth, kHeight);
      opaque_scene.options.fetch_ghost_layers = translucent_scene.options.fetch_ghost_layers = false;
      const auto opaque = compare(f, opaque_scene);
      EXPECT_LE(opaque.band_differing, opaque.band_pixels / 8) << name_of(l, c) << ": " << describe(opaque);
      EXPECT_EQ(opaque.differing, opaque.band_differing) << name_of(l, c) << ": " << describe(opaque);
      const auto translucent = compare(f, translucent_scene);
      EXPECT_LE(translucent.band_differing, translucent.band_pixels / 5) << name_of(l, c) << ": " << describe(translucent);
      EXPECT_EQ(translucent.differing, translucent.band_differing) << name_of(l, c) << ": " << describe(translucent);
      if (l.ghost_hi < 2) one_sided += opaque.band_differing;
      std::printf("%s: opaque %s; translucent %s\n", name_of(l, c).c_str(), describe(opaque).c_str(),
                  describe(translucent).c_str());
    }
  // What fetching the layers removes (NearMissChecksOfOpaqueIsosurfacesStayWithinMeasuredBounds).
  EXPECT_GT(one_sided, 0u);
}

// " trapezoid" or " pre-integrated", for test messages.
std::string integration_name(vismo::VolumeIntegration integration) {
  return integration == vismo::VolumeIntegration::trapezoid ? " trapezoid" : " pre-integrated";
}

// What a lattice march of volumes and mixed scenes shares with the
// assembled grid, the compositing of the layers aside: coverage, every
// pixel within one 8-bit level in the crossing band and outside it, and the
// float channels within 2e-6. Returns the float comparison.
vismo_test::ImageDiff expect_assembled_grids_image(const DecomposedField& f, const Scene& s, const std::string& what) {
  const auto d = compare(f, s);
  EXPECT_GT(d.band_pixels, 100u) << what;
  EXPECT_EQ(d.coverage, 0u) << what << describe(d);
  EXPECT_LE(d.band_max_levels, 1) << what << describe(d);
  EXPECT_LE(d.rest_max_levels, 1) << what << describe(d);
  const auto raw = vismo_test::diff_images(render_local(f.blocks(), s).image, render_local({f.reference()}, s).image);
  EXPECT_LE(raw.max_rgba, 2e-6) << what << vismo_test::describe(raw, s.width);
  EXPECT_EQ(raw.coverage_pixels, 0u) << what << vismo_test::describe(raw, s.width);
  return raw;
}

// Volume scenes of placed blocks march the global lattice as well
// (kernels/volume.hpp, scene_step): each segment between two lattice points
// is integrated whole, from the same two samples, by the one block whose
// half-open region holds the high corner of its bounding box, which reaches
// at most a voxel below that block's low faces (one low ghost layer, which
// every layout has) and never past its gap node. What remains is the
// compositing of the blocks' layers front to back, which rounds
// differently: measured at most 4e-7 of a channel (one pixel of 6,144
// rounds to another 8-bit level), in the crossing band and outside it,
// trapezoidal and pre-integrated, at every layout, node- and cell-centred.
// (Integrating the straddling step as two pieces, one per block, gave up to
// 5/255 in the band; leaving out the macro cells a block sees through its
// low ghost layers loses the segments whose absorbing part lies in the
// neighbour: 4e-5 of a channel, 1,420 pixels, at 3-D 2x2x2 ghost 2.)
TEST(DisjointDecomposition, LatticeMarchedVolumesMatchTheAssembledGrid) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
        const std::string what = name_of(l, c) + integration_name(integration) + ": ";
        const auto raw = expect_assembled_grids_image(f, volume_scene(integration), what);
        std::printf("%smax |rgba| %g, %zu depths differ\n", what.c_str(), raw.max_rgba, raw.depth_pixels);
      }
    }
}

}  // namespace

namespace {

// The lattice march of placed volume blocks on every compiled backend and
// batch size against the scalar backend at one lane: each backend decides
// the segments' owners with its own arithmetic (Highway's fused
// multiply-adds round differently), alike in every block.
TEST(DisjointDecomposition, EveryBackendMarchesPlacedVolumesAsTheScalarBackend) {
  for (const Layout& l : {layouts()[3], layouts()[7]}) {
    const DecomposedField f = make_field(l, Centring::cell);
    for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
      Scene s = volume_scene(integration);
      s.options.backend = Backend::scalar;
      s.options.batch_size = 1;
      const Image reference = render_local(f.blocks(), s).image;
      for (const Backend backend : available_backends())
        for (const int batch : {3, 16, 256}) {
          s.options.backend = backend;
          s.options.batch_size = batch;
          const auto d = vismo_test::diff_images(render_local(f.blocks(), s).image, reference);
          EXPECT_LE(d.max_rgba, 1e-5) << l.name << " " << backend_name(backend) << " N " << batch << ": "
                                      << vismo_test::describe(d, kWidth);
          EXPECT_EQ(d.coverage_pixels, 0u) << l.name << " " << backend_name(backend) << " N " << batch;
        }
    }
  }
}

}  // namespace

namespace {

// Mixed scenes of placed blocks (here a volume, a translucent isosurface of
// its field and a translucent slice) march segment by segment as volumes
// do: the segment's owner integrates its volume and shades the surfaces and
// slices met in it, in ray order, at points up to a voxel below its low
// faces. Their central normals read one node further: with two low and two
// high ghost layers (held, or fetched: every layout here) the image is the assembled grid's but for the compositing of the
// layers (measured: at most 3e-7 of a channel, one pixel of 6,144 rounding
// to the next level; depth bitwise), without the near-miss checks of
// HitCorrection::quadratic (their margins are each block's own).
TEST(DisjointDecomposition, LatticeMarchedMixedScenesWithTwoGhostLayersMatchTheAssembledGrid) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
        Scene s = mixed_scene(integration);
        s.options.hit_correction = HitCorrection::none;
        const std::string what = name_of(l, c) + integration_name(integration) + ": ";
        const auto raw = expect_assembled_grids_image(f, s, what);
        EXPECT_EQ(raw.depth_pixels, 0u) << what << vismo_test::describe(raw, kWidth);
      }
    }
}

// What the mixed scenes' lattice march does not make equal without the
// ghost layers a block lacks (fetch_ghost_layers off), measured: with
// one ghost layer on a side the normals of hits near that face are
// one-sided (up to 6 % of the band, 4/255); the near-miss checks of
// HitCorrection::quadratic (the default) add a few grazing pixels (up to
// 10/255). Outside the crossing band, and in coverage, equal.
TEST(DisjointDecomposition, LatticeMarchedMixedScenesWithoutFetchedLayersStayWithinMeasuredBounds) {
  for (const Centring c : kCentrings)
    for (const Layout& l : layouts()) {
      const DecomposedField f = make_field(l, c);
      for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated})
        for (const auto correction : {HitCorrection::none, HitCorrection::quadratic}) {
          Scene s = mixed_scene(integration);
          s.options.hit_correction = correction;
          s.options.fetch_ghost_layers = false;
          const auto d = compare(f, s);
          const std::string what = name_of(l, c) +
                                   integration_name(integration) +
                                   (correction == HitCorrection::none ? ", no correction: " : ", quadratic: ");
          EXPECT_EQ(d.coverage, 0u) << what << describe(d);
          EXPECT_LE(d.rest_max_levels, 1) << what << describe(d);
          EXPECT_LE(d.band_differing, d.band_pixels / 16) << what << describe(d);
          EXPECT_LE(d.band_max_levels, 12) << what << describe(d);
          std::printf("mixed %s%s\n", what.c_str(), describe(d).c_str());
        }
    }
}

}  // namespace

namespace {

// A segment is its owner's, the block whose region holds the high corner of
// its bounding box, even where it does not pass through that region: one
// that crosses an x and a y face in one step near their edge goes from the
// block below along y through the one diagonally below to the one below
// along x (or the other way round). The owner's rays therefore start in its
// low ghost layers (BlockFrame::reach_below). Seen here with a transfer
// function wide enough to absorb on most of the field's values and a ray
// that runs nearly in the plane of the y cut (before: one pixel of 19,200
// off by 2.2/255 at 3x2x1, 3.4/255 at 2x3x1; now within 1e-4 of a level).
TEST(DisjointDecomposition, SegmentsOwnedAcrossAnEdgeOfTwoFacesMatchTheAssembledGrid) {
  const std::array<int, 3> nodes{97, 49, 49};
  for (const std::array<int, 3> parts : {std::array<int, 3>{3, 2, 1}, std::array<int, 3>{2, 3, 1}}) {
    BlockShape shape;
    for (int a = 0; a < 3; ++a) {
      shape.cuts[static_cast<std::size_t>(a)] =
          even_cuts(nodes[static_cast<std::size_t>(a)], parts[static_cast<std::size_t>(a)]);
      shape.ghosts.lo[a] = shape.ghosts.hi[a] = 1;
    }
    const DecomposedField f(nodes, shape);
    for (const auto integration : {vismo::VolumeIntegration::trapezoid, vismo::VolumeIntegration::preintegrated}) {
      Scene s = volume_scene(integration);
      s.width = 160;
      s.height = 120;
      s.volume->transfer = TransferFunction::gaussian(1.0, 0.4, 1.0, Colormap::named("viridis"), 0.0, 2.0);
      s.camera = default_camera(field_bounds(f.reference()), s.width, s.height);
      const std::string what = std::to_string(parts[0]) + "x" + std::to_string(parts[1]) + "x1" +
                               integration_name(integration) + ": ";
      const auto raw = expect_assembled_grids_image(f, s, what);
      std::printf("%smax |rgba| %g, %zu depths differ\n", what.c_str(), raw.max_rgba, raw.depth_pixels);
    }
  }
}

}  // namespace
