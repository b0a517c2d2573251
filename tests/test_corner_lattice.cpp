// CornerLattice: the footprints it gathers from shared corners are
// screen_footprint's of each cell's box, bit for bit, for cameras outside,
// inside and behind the block, orthographic ones, and blocks whose box
// clamps the macro cells (ghost layers, a last cell cut short).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "frame/corner_lattice.hpp"

namespace {

using vismo::Box3;
using vismo::Camera;
using vismo::PixelRect;
using vismo::Vec3d;
using vismo::detail::BlockFrame;
using vismo::detail::BlockTable;
using vismo::detail::CornerLattice;

BlockTable table_of(int block_size, int nx, int ny, int nz) {
  BlockTable t;
  t.block_size = block_size;
  t.cells[0] = nx;
  t.cells[1] = ny;
  t.cells[2] = nz;
  return t;
}

// Every cell marked; each footprint compared with the cell alone's.
void expect_cells_match(const BlockTable& table, const BlockFrame& frame, const Camera& camera, int width, int height) {
  const std::vector<std::uint8_t> marks(static_cast<std::size_t>(table.cells[0]) * table.cells[1] * table.cells[2], 1);
  CornerLattice lattice(table, frame);
  lattice.project(camera, width, height, marks.data(), 2);
  int mismatches = 0;
  for (int c = 0; c < table.cells[2]; ++c)
    for (int b = 0; b < table.cells[1]; ++b)
      for (int a = 0; a < table.cells[0]; ++a) {
        const PixelRect got = lattice.footprint(camera, width, height, a, b, c);
        const PixelRect want = vismo::detail::screen_footprint(camera, width, height, lattice.cell_box(a, b, c));
        if (got.x0 != want.x0 || got.y0 != want.y0 || got.x1 != want.x1 || got.y1 != want.y1) ++mismatches;
      }
  EXPECT_EQ(mismatches, 0);
}

// A 9x7x5-cell block of 4-node macro cells whose box is inside the array:
// one node in at the low y end, more than a cell in at both x ends (cells
// wholly outside the box), the last cells cut short in y and z.
BlockFrame clamped_frame() {
  const Vec3d origin{-0.1, 0.2, 0.3}, spacing{0.02, 0.03, 0.025};
  return {Box3{{origin.x + 0.1, origin.y + 0.03, origin.z}, {origin.x + 0.6, origin.y + 0.8, origin.z + 0.47}},
          origin, spacing};
}

TEST(CornerLattice, FootprintsAreThoseOfEachCellFromRandomCameras) {
  const BlockTable table = table_of(4, 9, 7, 5);
  const BlockFrame frame = clamped_frame();
  std::mt19937 rng(20);
  std::uniform_real_distribution<double> around(-3.0, 3.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3d eye{around(rng), around(rng), around(rng)};
    const Vec3d target{0.25 + 0.1 * around(rng), 0.6 + 0.1 * around(rng), 0.5 + 0.1 * around(rng)};
    expect_cells_match(table, frame, Camera::perspective(eye, target, {0, 1, 0}, 20.0 + 10.0 * (trial % 4)), 97, 61);
    expect_cells_match(table, frame, Camera::orthographic(eye, target, {0, 0, 1}, 1.5), 64, 33);
  }
}

TEST(CornerLattice, FootprintsAreThoseOfEachCellWithTheEyeInsideOrAmongTheCells) {
  const BlockTable table = table_of(4, 9, 7, 5);
  const BlockFrame frame = clamped_frame();
  // Inside the block (corners behind the eye), on a cell's face, far away.
  expect_cells_match(table, frame, Camera::perspective({0.2, 0.5, 0.5}, {1, 1, 1}, {0, 1, 0}, 60.0), 80, 40);
  expect_cells_match(table, frame, Camera::perspective({0.06, 0.44, 0.4}, {0.06, 0.44, 3}, {0, 1, 0}, 90.0), 80, 40);
  expect_cells_match(table, frame, Camera::perspective({1e6, 2e6, -3e6}, {0.3, 0.6, 0.5}, {0, 1, 0}, 1e-3), 80, 40);
}

TEST(CornerLattice, ProjectsOnlyAroundMarkedCells) {
  const BlockTable table = table_of(2, 6, 6, 6);
  const BlockFrame frame{Box3{{0, 0, 0}, {1.2, 1.2, 1.2}}, {0, 0, 0}, {0.1, 0.1, 0.1}};
  std::vector<std::uint8_t> marks(216, 0);
  marks[table.index(2, 3, 4)] = 1;
  const Camera camera = Camera::perspective({0.6, 0.6, 5}, {0.6, 0.6, 0.6}, {0, 1, 0}, 30.0);
  CornerLattice lattice(table, frame);
  lattice.project(camera, 50, 50, marks.data(), 1);
  const PixelRect got = lattice.footprint(camera, 50, 50, 2, 3, 4);
  const PixelRect want = vismo::detail::screen_footprint(camera, 50, 50, lattice.cell_box(2, 3, 4));
  EXPECT_EQ(got.x0, want.x0);
  EXPECT_EQ(got.y1, want.y1);
  EXPECT_FALSE(want.empty());
}

}  // namespace
