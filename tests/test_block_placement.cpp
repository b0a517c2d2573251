// What a block's description makes of it: the gap node a disjoint block
// renders from its high ghost layer, periodic wrap cells, per-side ghost
// widths, views checked against the allocated array, and errors that give
// a node's global index.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <limits>
#include <vector>

#include "error_message.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/statistics.hpp"
#include "vismo/vismo.hpp"

namespace {

using vismo::Centring;
using vismo::Dims3;
using vismo::FieldLayout;
using vismo::FieldView;
using vismo::GhostWidths;
using vismo::GridPlacement;

// A layout of `owned` nodes with ghosts lo/hi on every axis, placed at
// global `offset` of `global` nodes.
FieldLayout placed(GhostWidths g, vismo::Index3 offset, vismo::Index3 global, bool periodic_x = false) {
  FieldLayout layout;
  layout.ghosts = g;
  GridPlacement p;
  p.offset = offset;
  p.global = global;
  p.periodic[0] = periodic_x;
  layout.placement = p;
  return layout;
}

GhostWidths widths(int lo, int hi) { return GhostWidths{{lo, lo, lo}, {hi, hi, hi}}; }

TEST(BlockPlacement, DisjointBlockRendersTheGapCellFromItsFirstHighGhost) {
  // Owns x nodes 10..19 of 30 (a neighbour above), all of y and z.
  std::vector<float> data(static_cast<std::size_t>((10 + 1 + 2) * (8 + 3) * (6 + 3)), 1.0f);
  const FieldView<float> v(data.data(), {10, 8, 6}, {1.0, 0, 0}, {0.1, 0.1, 0.1},
                           placed(widths(1, 2), {10, 0, 0}, {30, 8, 6}), "rho");
  EXPECT_EQ(v.owned_dims().x, 10);
  EXPECT_EQ(v.dims().x, 11);  // the gap node 20, the neighbour's first
  EXPECT_EQ(v.dims().y, 8);   // the domain ends: nothing to add
  EXPECT_EQ(v.ghost_above(0), 1);
  EXPECT_EQ(v.ghost_above(1), 2);
  EXPECT_EQ(v.ghost_below(0), 1);
  EXPECT_DOUBLE_EQ(v.bounds().hi.x, 1.0 + 10 * 0.1);
  EXPECT_EQ(v.interior_node_count(), 10 * 8 * 6);
  const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(v);
  EXPECT_EQ(g.cell_lo[0], -1.0f);
  EXPECT_EQ(g.cell_hi[0], 11.0f - 2.0f + 1.0f);
  EXPECT_EQ(g.cell_hi[1], 8.0f - 2.0f + 2.0f);
}

TEST(BlockPlacement, PeriodicAxisRendersTheWrapCellAndSharedFacesStayAsTheyAre) {
  std::vector<float> data(static_cast<std::size_t>(12 * 10 * 10), 1.0f);
  const FieldView<float> last(data.data(), {10, 8, 8}, {}, {1, 1, 1}, placed(widths(1, 1), {20, 0, 0}, {30, 8, 8}, true),
                              "rho");
  EXPECT_EQ(last.dims().x, 11);  // node 30 is the ghost copy of node 0
  FieldLayout shared = placed(widths(1, 1), {0, 0, 0}, {10, 8, 8});
  shared.placement->ownership = vismo::Ownership::shared_faces;
  const FieldView<float> s(data.data(), {10, 8, 8}, {}, {1, 1, 1}, shared, "rho");
  EXPECT_EQ(s.dims().x, 10);
  EXPECT_EQ(s.ghost_above(0), 1);
}

TEST(BlockPlacement, DisjointBlockWithoutAHighGhostIsRefused) {
  std::vector<float> data(1000, 1.0f);
  const std::string m = vismo_test::message_of<vismo::InvalidArgument>([&] {
    FieldView<float>(data.data(), {5, 5, 5}, {}, {1, 1, 1}, placed(GhostWidths{{1, 1, 1}, {0, 1, 1}}, {0, 0, 0}, {10, 5, 5}),
                     "rho");
  });
  EXPECT_NE(m.find("'rho'"), std::string::npos) << m;
  EXPECT_NE(m.find("high ghost layer along x"), std::string::npos) << m;
  EXPECT_NE(m.find("global 4"), std::string::npos) << m;
}

TEST(BlockPlacement, PlacementOutsideTheGlobalGridIsRefused) {
  std::vector<float> data(1000, 1.0f);
  const std::string m = vismo_test::message_of<vismo::InvalidArgument>([&] {
    FieldView<float>(data.data(), {5, 5, 5}, {}, {1, 1, 1}, placed(widths(1, 1), {0, 3, 0}, {10, 6, 5}), "rho");
  });
  EXPECT_NE(m.find("outside the global grid along y"), std::string::npos) << m;
}

TEST(BlockPlacement, ViewsReachingPastTheAllocatedArrayAreRefusedNamingTheField) {
  std::vector<float> data(static_cast<std::size_t>(12 * 12 * 12), 1.0f);
  FieldLayout layout;
  layout.ghost = 1;
  layout.allocated = {12, 12, 12};
  EXPECT_NO_THROW(FieldView<float>(data.data(), {10, 10, 10}, {}, {1, 1, 1}, layout, "u"));
  const std::string too_many = vismo_test::message_of<vismo::InvalidArgument>([&] { FieldView<float>(data.data(), {11, 10, 10}, {}, {1, 1, 1}, layout, "u"); });
  EXPECT_NE(too_many.find("'u' reaches past its allocated array along x"), std::string::npos) << too_many;
  EXPECT_NE(too_many.find("need 13 nodes, 12 allocated"), std::string::npos) << too_many;
  // Strides of a larger array than the one declared.
  layout.strides = {1, 14, 14 * 12};
  const std::string strided = vismo_test::message_of<vismo::InvalidArgument>([&] { FieldView<float>(data.data(), {10, 10, 10}, {}, {1, 1, 1}, layout, "u"); });
  EXPECT_NE(strided.find("'u' reaches past its allocated array"), std::string::npos) << strided;
}

TEST(BlockPlacement, NonFiniteNodesAreReportedWithTheirGlobalIndex) {
  // Owns nodes 20..29 of x, ghost 1; a NaN at owned node (3, 2, 1).
  const int ax = 12, ay = 7, az = 7;
  std::vector<float> data(static_cast<std::size_t>(ax * ay * az), 0.5f);
  data[static_cast<std::size_t>((3 + 1) + ax * ((2 + 1) + ay * (1 + 1)))] = std::numeric_limits<float>::quiet_NaN();
  FieldLayout layout = placed(widths(1, 1), {20, 0, 0}, {40, 5, 5});
  const FieldView<float> v(data.data(), {10, 5, 5}, {}, {1, 1, 1}, layout, "rho");
  const std::string m = vismo_test::message_of<vismo::InvalidArgument>([&] { vismo::field_moments(vismo::AnyField{v}); });
  EXPECT_NE(m.find("node (3, 2, 1) (global node (23, 2, 1))"), std::string::npos) << m;
}

TEST(BlockPlacement, StatisticsCountOwnedNodesOnly) {
  const int ax = 12, ay = 7, az = 7;
  std::vector<float> data(static_cast<std::size_t>(ax * ay * az), 1.0f);
  // The high ghost layer (the gap node's plane and beyond) holds 100s: not counted.
  for (int k = 0; k < az; ++k)
    for (int j = 0; j < ay; ++j) data[static_cast<std::size_t>(11 + ax * (j + ay * k))] = 100.0f;
  const FieldView<float> v(data.data(), {10, 5, 5}, {}, {1, 1, 1}, placed(widths(1, 1), {0, 0, 0}, {40, 5, 5}), "rho");
  ASSERT_EQ(v.dims().x, 11);
  const vismo::Moments m = vismo::field_moments(vismo::AnyField{v});
  EXPECT_EQ(m.count, 10 * 5 * 5);
  EXPECT_DOUBLE_EQ(m.mean, 1.0);
}

TEST(BlockPlacement, CellCentredValuesSitAtCellCentres) {
  std::vector<float> data(static_cast<std::size_t>(12 * 12 * 12), 1.0f);
  FieldLayout layout;
  layout.ghost = 1;
  layout.centring = Centring::cell;
  const FieldView<float> v(data.data(), {10, 10, 10}, {1.0, 2.0, 3.0}, {0.5, 0.5, 0.5}, layout, "p");
  EXPECT_DOUBLE_EQ(v.origin().x, 1.25);
  EXPECT_DOUBLE_EQ(v.bounds().hi.z, 3.25 + 9 * 0.5);
}

}  // namespace
