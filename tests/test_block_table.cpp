// Block tables and the active-run traversal that block skipping rests on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "spheres.hpp"
#include "vismo/detail/block_table.hpp"
#include "vismo/detail/short_gaps.hpp"
#include "vismo/vismo.hpp"

namespace {

std::vector<float> random_values(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = u(rng);
  return v;
}

}  // namespace

TEST(BlockTable, RangesCoverEveryNodeOfTheCellAndItsUpperFaces) {
  const vismo::Dims3 d{13, 9, 17};
  const std::vector<float> v = random_values(static_cast<std::size_t>(d.x * d.y * d.z), 1);
  const vismo::FieldView<float> f(v.data(), d);
  for (int block : {1, 3, 4, 8, 100}) {
    const vismo::detail::BlockTable t = vismo::detail::build_block_table(f, block, 2);
    for (int c = 0; c < t.cells[2]; ++c)
      for (int b = 0; b < t.cells[1]; ++b)
        for (int a = 0; a < t.cells[0]; ++a) {
          float lo = std::numeric_limits<float>::infinity(), hi = -lo;
          for (std::int64_t k = c * block; k <= std::min<std::int64_t>((c + 1) * block, d.z - 1); ++k)
            for (std::int64_t j = b * block; j <= std::min<std::int64_t>((b + 1) * block, d.y - 1); ++j)
              for (std::int64_t i = a * block; i <= std::min<std::int64_t>((a + 1) * block, d.x - 1); ++i) {
                lo = std::min(lo, f(i, j, k));
                hi = std::max(hi, f(i, j, k));
              }
          EXPECT_EQ(t.min[t.index(a, b, c)], lo) << "block " << block;
          EXPECT_EQ(t.max[t.index(a, b, c)], hi) << "block " << block;
        }
    // Every cell of the grid lies inside some macro cell.
    for (int axis = 0; axis < 3; ++axis) EXPECT_GE(t.cells[axis] * block, d[axis] - 1);
  }
}

TEST(BlockTable, NonFiniteValueNamesFieldAndNode) {
  const vismo::Dims3 d{6, 5, 4};
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                    -std::numeric_limits<float>::infinity()}) {
    std::vector<float> v(static_cast<std::size_t>(d.x * d.y * d.z), 0.5f);
    v[static_cast<std::size_t>(2 + 6 * (3 + 5 * 1))] = bad;
    const vismo::FieldView<float> f(v.data(), d, {0, 0, 0}, {1, 1, 1}, {}, "density");
    try {
      vismo::detail::build_block_table(f, 2);
      FAIL() << "no error for " << bad;
    } catch (const vismo::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("density"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("(2, 3, 1)"), std::string::npos) << e.what();
    }
  }
}

TEST(BlockTable, DoubleBeyondFloatRangeIsAnErrorNotGarbage) {
  const vismo::Dims3 d{3, 3, 3};
  std::vector<double> v(27, 1.0);
  v[13] = 1e300;
  const vismo::FieldView<double> f(v.data(), d, {0, 0, 0}, {1, 1, 1}, {}, "pressure");
  EXPECT_THROW(vismo::detail::build_block_table(f, 2), vismo::InvalidArgument);
}

namespace {

// Up to `max_cells` macro cells along each axis, each active with
// probability `density`.
std::vector<std::uint8_t> random_cells(std::mt19937& rng, int max_cells, float density, int (&cells)[3]) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int& c : cells) c = 1 + static_cast<int>(u(rng) * static_cast<float>(max_cells));
  std::vector<std::uint8_t> active(static_cast<std::size_t>(cells[0] * cells[1] * cells[2]));
  for (auto& a : active) a = u(rng) < density ? 1 : 0;
  return active;
}

}  // namespace

TEST(ActiveRuns, SkipDistancesAreChessboardDistancesToActiveCells) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    int cells[3];
    const std::vector<std::uint8_t> active = random_cells(rng, 12, 0.05f * u(rng), cells);
    const int cap = 5;
    const std::vector<std::uint8_t> dist = vismo::detail::skip_distances(active, cells, cap);
    for (int c = 0; c < cells[2]; ++c)
      for (int b = 0; b < cells[1]; ++b)
        for (int a = 0; a < cells[0]; ++a) {
          int best = cap;
          for (int z = 0; z < cells[2]; ++z)
            for (int y = 0; y < cells[1]; ++y)
              for (int x = 0; x < cells[0]; ++x)
                if (active[static_cast<std::size_t>(x + cells[0] * (y + cells[1] * z))])
                  best = std::min(best, std::max({std::abs(x - a), std::abs(y - b), std::abs(z - c)}));
          ASSERT_EQ(dist[static_cast<std::size_t>(a + cells[0] * (b + cells[1] * c))], best)
              << "trial " << trial << " cell " << a << "," << b << "," << c;
        }
  }
}

// short_gap_cells against its definition taken cell by cell: an inactive
// cell is filled exactly when, along some axis, the nearest active cells on
// both sides of it leave at most kWidestShortGap cells between them, all
// with values within their ends' ranges. Random marks and ranges, with
// the values of the cells between either inside the ends' hull or just past it.
TEST(ShortGaps, FilledExactlyWhereAnAxisLineHasAShortGapOfValuesBetweenItsEnds) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::size_t filled = 0, refused = 0;
  for (int trial = 0; trial < 60; ++trial) {
    int cells[3];
    const std::vector<std::uint8_t> active = random_cells(rng, 9, 0.2f + 0.6f * u(rng), cells);
    vismo::detail::BlockTable table;
    for (int a = 0; a < 3; ++a) table.cells[a] = cells[a];
    table.min.resize(active.size());
    table.max.resize(active.size());
    for (std::size_t m = 0; m < active.size(); ++m) {
      // Active cells span [0, 1] or more; the others mostly lie inside it.
      const bool wide = active[m] != 0 || u(rng) < 0.2f;
      table.min[m] = wide ? -0.1f * u(rng) : 0.1f + 0.3f * u(rng);
      table.max[m] = wide ? 1.0f + 0.1f * u(rng) : 0.5f + 0.4f * u(rng);
    }
    const std::vector<std::size_t> got = vismo::detail::short_gap_cells(table, active);
    ASSERT_TRUE(std::is_sorted(got.begin(), got.end()));
    ASSERT_TRUE(std::adjacent_find(got.begin(), got.end()) == got.end());
    std::vector<std::uint8_t> want(active.size(), 0);
    const auto index = [&](const int (&p)[3]) {
      return static_cast<std::size_t>(p[0] + cells[0] * (p[1] + cells[1] * p[2]));
    };
    for (int z = 0; z < cells[2]; ++z)
      for (int y = 0; y < cells[1]; ++y)
        for (int x = 0; x < cells[0]; ++x) {
          const int at[3] = {x, y, z};
          if (active[index(at)] != 0) continue;
          for (int a = 0; a < 3 && want[index(at)] == 0; ++a) {
            // The nearest active cells before and after along axis a.
            int before = at[a] - 1, after = at[a] + 1;
            int p[3] = {x, y, z};
            while (before >= 0 && (p[a] = before, active[index(p)] == 0)) --before;
            while (after < cells[a] && (p[a] = after, active[index(p)] == 0)) ++after;
            if (before < 0 || after >= cells[a] || after - before - 1 > vismo::detail::kWidestShortGap) continue;
            p[a] = before;
            const std::size_t lo_end = index(p);
            p[a] = after;
            const std::size_t hi_end = index(p);
            const float lo = std::min(table.min[lo_end], table.min[hi_end]);
            const float hi = std::max(table.max[lo_end], table.max[hi_end]);
            bool between = true;
            for (int k = before + 1; k < after; ++k) {
              p[a] = k;
              between = between && table.min[index(p)] >= lo && table.max[index(p)] <= hi;
            }
            want[index(at)] = between ? 1 : 0;
            refused += between ? 0 : 1;
          }
        }
    std::vector<std::size_t> expected;
    for (std::size_t m = 0; m < want.size(); ++m)
      if (want[m] != 0) expected.push_back(m);
    ASSERT_EQ(got, expected) << "trial " << trial;
    filled += got.size();
  }
  // Both outcomes are exercised.
  EXPECT_GT(filled, 100u);
  EXPECT_GT(refused, 20u);
}

// A line of cells along each axis in turn: gaps of one and two cells of
// values between their ends are filled, three are not, nor one whose value
// lies beyond both ends (between two separate features), nor the cells
// before the first active cell or after the last.
TEST(ShortGaps, LinesAlongEachAxis) {
  //                     0  1  2  3  4  5  6  7  8  9 10 11 12 13 14 15
  const int marks[] = {0, 1, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0};
  const float high[] = {5, 1, .5f, 1, .5f, .5f, 1, .5f, .5f, .5f, 1, 3, 1, .5f, .5f, .5f};
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE("axis " + std::to_string(axis));
    vismo::detail::BlockTable table;
    table.cells[0] = table.cells[1] = table.cells[2] = 1;
    table.cells[axis] = 16;
    std::vector<std::uint8_t> active(16);
    table.min.assign(16, 0.0f);
    table.max.resize(16);
    for (int k = 0; k < 16; ++k) {
      active[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(marks[k]);
      table.max[static_cast<std::size_t>(k)] = high[k];
    }
    EXPECT_EQ(vismo::detail::short_gap_cells(table, active), (std::vector<std::size_t>{2, 4, 5}));
  }
}

// The runs next_active_run returns, followed from entry to exit, must cover
// exactly the points of the ray that lie in active cells (checked by dense
// sampling away from cell faces).
TEST(ActiveRuns, MatchDenseSamplingOfActiveCells) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 400; ++trial) {
    const int cells[3] = {1 + static_cast<int>(u(rng) * 6), 1 + static_cast<int>(u(rng) * 6),
                          1 + static_cast<int>(u(rng) * 6)};
    const float B = 4.0f;
    std::vector<std::uint8_t> active(static_cast<std::size_t>(cells[0] * cells[1] * cells[2]));
    const float density = u(rng);
    for (auto& a : active) a = u(rng) < density ? 1 : 0;
    const std::vector<std::uint8_t> skip = vismo::detail::skip_distances(active, cells, 16);
    // Half the trials leap over empty cells with the distance map.
    const vismo::detail::ActiveGrid grid{active.data(), trial % 2 ? skip.data() : nullptr, {cells[0], cells[1], cells[2]}, B};
    const vismo::Vec3f size{cells[0] * B, cells[1] * B, cells[2] * B};
    // A chord of the grid box between two random boundary-ish points; some
    // rays get an exactly zero direction component.
    vismo::Vec3f p0{u(rng) * size.x, u(rng) * size.y, u(rng) * size.z};
    vismo::Vec3f p1{u(rng) * size.x, u(rng) * size.y, u(rng) * size.z};
    if (trial % 5 == 0) p1.y = p0.y;
    if (trial % 7 == 0) p1.z = p0.z;
    const vismo::Vec3f d = (p1 - p0) * 0.5f;  // t in [0, 2] spans p0 -> p1
    const float t_exit = 2.0f;
    std::vector<std::pair<float, float>> runs;
    float from = 0.0f, start, end;
    while (vismo::detail::next_active_run(grid, p0, d, from, t_exit, start, end)) {
      ASSERT_LE(start, end);
      ASSERT_GE(start, from);
      runs.push_back({start, end});
      if (end >= t_exit) break;
      from = end;
      ASSERT_LT(runs.size(), 1000u) << "traversal does not progress";
    }
    for (int s = 0; s <= 2000; ++s) {
      const float t = t_exit * s / 2000.0f;
      const vismo::Vec3f p = p0 + d * t;
      bool near_face = false;
      int c[3];
      for (int a = 0; a < 3; ++a) {
        const float q = p[a] / B;
        near_face |= std::fabs(q - std::round(q)) < 1e-3f;
        c[a] = std::clamp(static_cast<int>(std::floor(q)), 0, cells[a] - 1);
      }
      if (near_face) continue;
      const bool is_active = active[static_cast<std::size_t>(c[0] + cells[0] * (c[1] + cells[1] * c[2]))] != 0;
      bool in_run = false;
      for (auto [a, b] : runs) in_run |= t >= a && t <= b;
      ASSERT_EQ(is_active, in_run) << "trial " << trial << " t " << t;
    }
  }
}

// Full distances count from each active cell to the nearest inactive one,
// the cells outside the grid counting as inactive; 0 in inactive cells.
TEST(ActiveRuns, FullDistancesAreChessboardDistancesToInactiveCellsOrTheOutside) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int trial = 0; trial < 50; ++trial) {
    int cells[3];  // large active regions
    const std::vector<std::uint8_t> active = random_cells(rng, 14, 1.0f - 0.05f * u(rng), cells);
    const int cap = 5;
    const std::vector<std::uint8_t> full = vismo::detail::full_distances(active, cells, cap);
    for (int c = 0; c < cells[2]; ++c)
      for (int b = 0; b < cells[1]; ++b)
        for (int a = 0; a < cells[0]; ++a) {
          const std::size_t m = static_cast<std::size_t>(a + cells[0] * (b + cells[1] * c));
          int best = active[m] != 0 ? cap : 0;
          // Over a margin of one layer outside the grid, all inactive.
          for (int z = -1; z <= cells[2] && best > 0; ++z)
            for (int y = -1; y <= cells[1]; ++y)
              for (int x = -1; x <= cells[0]; ++x) {
                const bool outside = x < 0 || y < 0 || z < 0 || x >= cells[0] || y >= cells[1] || z >= cells[2];
                if (outside || active[static_cast<std::size_t>(x + cells[0] * (y + cells[1] * z))] == 0)
                  best = std::min(best, std::max({std::abs(x - a), std::abs(y - b), std::abs(z - c)}));
              }
          ASSERT_EQ(full[m], best) << "trial " << trial << " cell " << a << "," << b << "," << c;
        }
  }
}

namespace {

// A random grid of macro cells, a random fraction of them active.
struct RandomMarks {
  int cells[3];
  float block = 4.0f;
  std::vector<std::uint8_t> active, skip;

  RandomMarks(std::mt19937& rng, int max_cells) {
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int& c : cells) c = 1 + static_cast<int>(u(rng) * static_cast<float>(max_cells));
    active.resize(static_cast<std::size_t>(cells[0] * cells[1] * cells[2]));
    const float density = u(rng) * u(rng);
    for (auto& a : active) a = u(rng) < density ? 1 : 0;
    skip = vismo::detail::skip_distances(active, cells, 16);
  }
  vismo::detail::ActiveGrid grid(bool leap) const {
    return vismo::detail::ActiveGrid{
        active.data(), leap ? skip.data() : nullptr, {cells[0], cells[1], cells[2]}, block};
  }
  // With column runs along `axis` towards `sign` (kept in `columns`).
  vismo::detail::ActiveGrid grid_with_columns(bool leap, int axis, int sign, std::vector<std::uint8_t>& columns,
                                      std::vector<std::uint8_t>& wide) const {
    columns = vismo::detail::column_runs(active, cells, axis, sign);
    wide = vismo::detail::wide_column_runs(active, cells, axis, sign);
    vismo::detail::ActiveGrid g = grid(leap);
    g.column_run = columns.data();
    g.wide_run = wide.data();
    g.run_axis = axis;
    g.run_sign = sign;
    return g;
  }
  bool is_active(const double q[3]) const {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>(std::floor(q[a] / block)), 0, cells[a] - 1);
    return active[static_cast<std::size_t>(c[0] + cells[0] * (c[1] + cells[1] * c[2]))] != 0;
  }
};

using Runs = std::vector<std::pair<float, float>>;

// Every run of `grid` along the ray, each search starting where the last run ended.
Runs walk_runs(const vismo::detail::ActiveGrid& grid, vismo::Vec3f o, vismo::Vec3f d, float t_exit) {
  Runs runs;
  float from = 0.0f, start = 0.0f, end = 0.0f;
  while (vismo::detail::next_active_run(grid, o, d, from, t_exit, start, end)) {
    runs.push_back({start, end});
    if (end >= t_exit || runs.size() > 1000) break;
    from = end;
  }
  return runs;
}

// A chord of the grid's box between two random points; some rays get an
// exactly zero direction component, some run along a face.
void random_chord(std::mt19937& rng, const RandomMarks& marks, int trial, vismo::Vec3f& o, vismo::Vec3f& d) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  vismo::Vec3f p0, p1;
  for (int a = 0; a < 3; ++a) {
    p0[a] = u(rng) * static_cast<float>(marks.cells[a]) * marks.block;
    p1[a] = u(rng) * static_cast<float>(marks.cells[a]) * marks.block;
  }
  if (trial % 5 == 0) p1.y = p0.y;
  if (trial % 7 == 0) p1.z = p0.z;
  if (trial % 11 == 0) p0.x = p1.x = marks.block * std::floor(p0.x / marks.block);
  o = p0;
  d = (p1 - p0) * 0.5f;  // t in [0, 2] spans p0 -> p1
}

// Calls visit(marks, o, d, trial) for `trials` random patterns of marks,
// each with a random chord o + t d, t in [0, 2].
template <class Visit>
void for_random_chords(unsigned seed, int max_cells, int trials, Visit&& visit) {
  std::mt19937 rng(seed);
  for (int trial = 0; trial < trials; ++trial) {
    const RandomMarks marks(rng, max_cells);
    vismo::Vec3f o, d;
    random_chord(rng, marks, trial, o, d);
    visit(marks, o, d, trial);
  }
}

}  // namespace

// Runs are a function of the ray and the marks alone: leaping over empty
// cells with the distance map gives bit for bit the runs of the cell by
// cell walk, however the walk restarts.
TEST(ActiveRuns, LeapsGiveTheRunsOfTheCellByCellWalk) {
  for_random_chords(11, 24, 2000, [](const RandomMarks& marks, vismo::Vec3f o, vismo::Vec3f d, int trial) {
    const Runs stepped = walk_runs(marks.grid(false), o, d, 2.0f);
    const Runs leapt = walk_runs(marks.grid(true), o, d, 2.0f);
    ASSERT_EQ(stepped, leapt) << "trial " << trial;
    for (std::size_t r = 1; r < stepped.size(); ++r)
      ASSERT_LT(stepped[r - 1].second, stepped[r].first) << "touching runs must merge; trial " << trial;
  });
}

// Leaping along column runs (with or without the distance map's cubes)
// gives the same runs too, for either axis and direction the runs take.
TEST(ActiveRuns, ColumnLeapsGiveTheRunsOfTheCellByCellWalk) {
  for_random_chords(13, 24, 2000, [](const RandomMarks& marks, vismo::Vec3f o, vismo::Vec3f d, int trial) {
    const int axis = trial % 3, sign = (trial / 3) % 2 != 0 ? 1 : -1;
    std::vector<std::uint8_t> columns, wide;
    const Runs stepped = walk_runs(marks.grid(false), o, d, 2.0f);
    ASSERT_EQ(stepped,
              walk_runs(marks.grid_with_columns(trial % 2 != 0, axis, sign, columns, wide), o, d, 2.0f))
        << "trial " << trial << ", columns along axis " << axis << " sign " << sign;
  });
}

// Column runs count the empty cells from each cell on, the way they point.
TEST(ActiveRuns, ColumnRunsCountEmptyCellsAlongTheirAxis) {
  const int cells[3] = {2, 1, 5};
  // Along z at x = 0: empty, active, empty, empty, empty; x = 1 all empty.
  std::vector<std::uint8_t> active(10, 0);
  active[0 + 2 * 1] = 1;
  const std::vector<std::uint8_t> down = vismo::detail::column_runs(active, cells, 2, 1);
  const std::vector<std::uint8_t> up = vismo::detail::column_runs(active, cells, 2, -1);
  const auto at = [](const std::vector<std::uint8_t>& r, int x, int z) {
    return r[static_cast<std::size_t>(x + 2 * z)];
  };
  const int toward_plus[5] = {1, 0, 3, 2, 1}, toward_minus[5] = {1, 0, 1, 2, 3};
  for (int z = 0; z < 5; ++z) {
    EXPECT_EQ(at(down, 0, z), toward_plus[z]) << "z " << z;
    EXPECT_EQ(at(up, 0, z), toward_minus[z]) << "z " << z;
    EXPECT_EQ(at(down, 1, z), 5 - z) << "z " << z;
    EXPECT_EQ(at(up, 1, z), z + 1) << "z " << z;
  }
  // Over the 3x3 columns (here 2x1, the grid's width): x = 1 sees x = 0's active cell.
  const std::vector<std::uint8_t> wide_down = vismo::detail::wide_column_runs(active, cells, 2, 1);
  for (int z = 0; z < 5; ++z) EXPECT_EQ(at(wide_down, 1, z), toward_plus[z]) << "z " << z;
  // Along x: the active cell's row.
  const std::vector<std::uint8_t> right = vismo::detail::column_runs(active, cells, 0, 1);
  EXPECT_EQ(at(right, 0, 1), 0);
  EXPECT_EQ(at(right, 1, 1), 1);
  EXPECT_EQ(at(right, 0, 0), 2);
}

// Column runs and wide column runs against counting cell by cell, for
// every axis and way, on grids of odd shapes (rows of one cell included).
TEST(ActiveRuns, ColumnRunsMatchCountingCellByCell) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 60; ++trial) {
    const RandomMarks marks(rng, 9);
    const int(&cells)[3] = marks.cells;
    const std::vector<std::uint8_t>& active = marks.active;
    const auto index = [&](const int(&c)[3]) {
      return static_cast<std::size_t>(c[0] + cells[0] * (c[1] + cells[1] * c[2]));
    };
    for (int axis = 0; axis < 3; ++axis)
      for (int sign : {-1, 1}) {
        const std::vector<std::uint8_t> runs = vismo::detail::column_runs(active, cells, axis, sign);
        const std::vector<std::uint8_t> wide = vismo::detail::wide_column_runs(active, cells, axis, sign);
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        // Active at c, or (wide) anywhere in the 3x3 cells across the axis.
        const auto blocked = [&](int(&c)[3], bool across) {
          for (int d1 = across ? -1 : 0; d1 <= (across ? 1 : 0); ++d1)
            for (int d2 = across ? -1 : 0; d2 <= (across ? 1 : 0); ++d2) {
              int n[3] = {c[0], c[1], c[2]};
              n[a1] += d1;
              n[a2] += d2;
              if (n[a1] < 0 || n[a2] < 0 || n[a1] >= cells[a1] || n[a2] >= cells[a2]) continue;
              if (active[index(n)] != 0) return true;
            }
          return false;
        };
        for (int z = 0; z < cells[2]; ++z)
          for (int y = 0; y < cells[1]; ++y)
            for (int x = 0; x < cells[0]; ++x) {
              const int at[3] = {x, y, z};
              for (bool across : {false, true}) {
                int count = 0;
                for (int c[3] = {x, y, z}; c[axis] >= 0 && c[axis] < cells[axis]; c[axis] += sign) {
                  if (blocked(c, across)) break;
                  ++count;
                }
                ASSERT_EQ((across ? wide : runs)[index(at)], count)
                    << "trial " << trial << " axis " << axis << " sign " << sign << (across ? " wide" : "")
                    << " cell " << x << "," << y << "," << z;
              }
            }
      }
  }
}

// Against a brute-force walk in double precision: every face crossing of
// the ray, sorted; each piece between two crossings is active or not by its
// midpoint, and consecutive active pieces form the runs. The traversal's
// runs must match up to float rounding of their ends, except pieces too
// short for float to tell apart (a ray grazing an edge or corner).
TEST(ActiveRuns, MatchABruteForceWalkThroughTheCells) {
  for_random_chords(5, 12, 2000, [](const RandomMarks& marks, vismo::Vec3f o, vismo::Vec3f d, int trial) {
    const double t_exit = 2.0;
    std::vector<double> cuts{0.0, t_exit};
    for (int a = 0; a < 3; ++a) {
      if (d[a] == 0.0f) continue;
      for (int f = 0; f <= marks.cells[a]; ++f) {
        const double t = (f * static_cast<double>(marks.block) - o[a]) / d[a];
        if (t > 0.0 && t < t_exit) cuts.push_back(t);
      }
    }
    std::sort(cuts.begin(), cuts.end());
    std::vector<std::pair<double, double>> expected;
    const double tiny = 1e-5;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
      const double t0 = cuts[k], t1 = cuts[k + 1];
      if (t1 - t0 < tiny) continue;
      const double tm = 0.5 * (t0 + t1);
      const double q[3] = {o.x + tm * d.x, o.y + tm * d.y, o.z + tm * d.z};
      if (!marks.is_active(q)) continue;
      if (!expected.empty() && t0 - expected.back().second < tiny)
        expected.back().second = t1;
      else
        expected.push_back({t0, t1});
    }
    Runs found;
    for (const auto& run : walk_runs(marks.grid(true), o, d, static_cast<float>(t_exit))) {
      if (run.second - run.first < tiny) continue;
      if (!found.empty() && run.first - found.back().second < tiny)
        found.back().second = run.second;
      else
        found.push_back(run);
    }
    ASSERT_EQ(found.size(), expected.size()) << "trial " << trial;
    for (std::size_t r = 0; r < found.size(); ++r) {
      EXPECT_NEAR(found[r].first, expected[r].first, 1e-5) << "trial " << trial << " run " << r;
      EXPECT_NEAR(found[r].second, expected[r].second, 1e-5) << "trial " << trial << " run " << r;
    }
  });
}

// Skipping must not change what is seen. It does move the sample positions
// (each run starts its own steps), so a ray that grazes a sphere within a
// fraction of a step may see it in one render and not the other, or (the
// near-miss check) find the other end of a chord shorter than a voxel: such
// flips (hit/miss, a hit on another sphere, or depths a quarter voxel
// apart) must stay rare, and every other pixel must agree to far below a
// voxel.
TEST(BlockSkipping, SameHitsAsMarchingEverything) {
  const vismo::spheres::Dataset data(vismo::spheres::with_size(64, 2, 0.5));
  const vismo::spheres::Params& p = data.params;
  const std::vector<vismo::AnyField>& blocks = data.blocks;
  const double h = p.spacing();
  for (const char* view : {"front", "oblique", "inside"}) {
    vismo::Scene scene = vismo::spheres::surface_scene(p, view, 200, 100);
    scene.options.step = 0.5f;
    scene.options.block_size = 0;
    const vismo::Image all = vismo::render_blocks(blocks, scene).image;
    for (int block : {1, 2, 5, 8}) {
      scene.options.block_size = block;
      const vismo::RenderResult skipped = vismo::render_blocks(blocks, scene);
      int flips = 0, agreeing = 0;
      double sum_sq = 0;
      for (std::size_t px = 0; px < all.pixel_count(); ++px) {
        const bool a = std::isfinite(all.depth()[px]), b = std::isfinite(skipped.image.depth()[px]);
        if (!a && !b) continue;
        const double dd = a && b ? std::fabs(double(all.depth()[px]) - skipped.image.depth()[px]) : 1e9;
        if (dd > 0.25 * h) {
          ++flips;
        } else {
          ++agreeing;
          sum_sq += dd * dd;
        }
      }
      // Measured: at most 12 flips of ~2700 hit pixels (0.45%, front view,
      // block 8), 6 before the near-miss checks.
      EXPECT_LE(flips, agreeing / 100) << view << " block " << block;
      // Measured RMS at most 0.005 h: float rounding of the shifted positions.
      EXPECT_LT(std::sqrt(sum_sq / agreeing), 0.01 * h) << view << " block " << block;
      EXPECT_LT(skipped.stats.samples, 0.6 * vismo::render_blocks(blocks, [&] {
                  vismo::Scene s = scene;
                  s.options.block_size = 0;
                  return s;
                }()).stats.samples)
          << "skipping should save samples";
    }
  }
}

TEST(BlockTable, ActiveMaxDifferenceIsTheLargestNeighbourStepInsideTheActiveSpans) {
  const vismo::Dims3 d{21, 14, 17};
  const std::vector<float> v = random_values(static_cast<std::size_t>(d.x * d.y * d.z), 9);
  const vismo::FieldView<float> f(v.data(), d);
  std::mt19937 rng(2);
  for (int block : {1, 3, 8, 100})
    for (int threads : {1, 2}) {
      const vismo::detail::BlockTable t = vismo::detail::build_block_table(f, block, 1);
      std::vector<std::uint8_t> active(t.size());
      for (auto& a : active) a = static_cast<std::uint8_t>(rng() % 3 == 0);
      // Brute force: every edge inside an active macro cell's span.
      float want[3] = {0, 0, 0}, want_second[3] = {0, 0, 0};
      const std::int64_t last[3] = {d.x - 1, d.y - 1, d.z - 1};
      for (int c = 0; c < t.cells[2]; ++c)
        for (int b = 0; b < t.cells[1]; ++b)
          for (int a = 0; a < t.cells[0]; ++a) {
            if (active[t.index(a, b, c)] == 0) continue;
            const std::int64_t lo[3] = {a * block, b * block, c * block};
            const std::int64_t hi[3] = {std::min<std::int64_t>(lo[0] + block, d.x - 1),
                                        std::min<std::int64_t>(lo[1] + block, d.y - 1),
                                        std::min<std::int64_t>(lo[2] + block, d.z - 1)};
            for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
              for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
                for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
                  if (i < hi[0]) want[0] = std::max(want[0], std::fabs(f(i + 1, j, k) - f(i, j, k)));
                  if (j < hi[1]) want[1] = std::max(want[1], std::fabs(f(i, j + 1, k) - f(i, j, k)));
                  if (k < hi[2]) want[2] = std::max(want[2], std::fabs(f(i, j, k + 1) - f(i, j, k)));
                  // Second differences at the span's nodes that have both neighbours in the field.
                  const std::int64_t at[3] = {i, j, k};
                  for (int axis = 0; axis < 3; ++axis) {
                    if (at[axis] == 0 || at[axis] == last[axis]) continue;
                    const std::int64_t e[3] = {axis == 0, axis == 1, axis == 2};
                    const float d2 = f(i + e[0], j + e[1], k + e[2]) - 2.0f * f(i, j, k) + f(i - e[0], j - e[1], k - e[2]);
                    want_second[axis] = std::max(want_second[axis], std::fabs(d2));
                  }
                }
          }
      float got[3], got_second[3], alone[3];
      vismo::detail::active_max_difference(f, t, active, got, threads, got_second);
      vismo::detail::active_max_difference(f, t, active, alone, threads);
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_EQ(got[axis], want[axis]) << "block " << block << " threads " << threads << " axis " << axis;
        EXPECT_EQ(alone[axis], want[axis]) << "block " << block << " threads " << threads << " axis " << axis;
        EXPECT_EQ(got_second[axis], want_second[axis]) << "block " << block << " threads " << threads << " axis " << axis;
      }
    }
  // No active cell: nothing bounds a leap, and none is taken (0 everywhere).
  const vismo::detail::BlockTable t = vismo::detail::build_block_table(f, 4, 1);
  float none[3];
  vismo::detail::active_max_difference(f, t, std::vector<std::uint8_t>(t.size(), 0), none);
  EXPECT_EQ(none[0], 0.0f);
  EXPECT_EQ(none[1], 0.0f);
  EXPECT_EQ(none[2], 0.0f);
}

// The one-pass survey gives, bit for bit, what its three separate steps give:
// float fields (unit stride, with the portable folds or the generic
// loops), a double field, a float field with x stride 2 and one whose y
// axis runs backwards through memory, every block size, thread counts
// that split the slabs unevenly, and with or without the slope bounds.
TEST(BlockTable, OnePassSurveyEqualsTableMarksAndDifferences) {
  const vismo::Dims3 d{21, 14, 17};
  const std::size_t count = static_cast<std::size_t>(d.x * d.y * d.z);
  const std::vector<float> v = random_values(count, 11);
  const std::vector<double> wide(v.begin(), v.end());
  std::vector<float> strided(2 * count, 7.0f);
  for (std::size_t m = 0; m < count; ++m) strided[2 * m] = v[m];
  const vismo::FieldView<float> unit(v.data(), d);
  const vismo::FieldView<double> doubles(wide.data(), d);
  const vismo::FieldLayout every_other{0, {2, 2 * d.x, 2 * d.x * d.y}};
  const vismo::FieldView<float> skipping(strided.data(), d, {0, 0, 0}, {1, 1, 1}, every_other);
  // y runs backwards through memory: node (i, j, k) of `v` at row ny - 1 - j.
  std::vector<float> mirrored(count);
  for (std::int64_t k = 0; k < d.z; ++k)
    for (std::int64_t j = 0; j < d.y; ++j)
      for (std::int64_t i = 0; i < d.x; ++i)
        mirrored[static_cast<std::size_t>(i + d.x * ((d.y - 1 - j) + d.y * k))] =
            v[static_cast<std::size_t>(i + d.x * (j + d.y * k))];
  const vismo::FieldLayout flipped_y{0, {1, -d.x, d.x * d.y}};
  const vismo::FieldView<float> flipped(mirrored.data() + (d.y - 1) * d.x, d, {0, 0, 0}, {1, 1, 1}, flipped_y);
  const float levels[2] = {0.35f, -0.8f};
  const auto check = [&](const auto& f, vismo::detail::SurveyRowsFloat rows, vismo::detail::BoxDifferencesFloat boxes) {
    for (int block : {1, 3, 4, 8, 100})
      for (int threads : {1, 2, 3})
        for (int level_count : {1, 2}) {
          SCOPED_TRACE("block " + std::to_string(block) + " threads " + std::to_string(threads) + " levels " +
                       std::to_string(level_count));
          const vismo::detail::BlockTable want = vismo::detail::build_block_table(f, block, threads, rows);
          const std::vector<std::uint8_t> want_active = vismo::detail::active_blocks(want, levels, level_count);
          float want_d[3], want_d2[3];
          vismo::detail::active_max_difference(f, want, want_active, want_d, threads, want_d2, boxes);
          std::vector<std::uint8_t> active;
          float got_d[3], got_d2[3];
          const vismo::detail::BlockTable got =
              vismo::detail::survey_active_cells(f, block, levels, level_count, active, got_d, got_d2, threads, rows, boxes);
          ASSERT_EQ(got.size(), want.size());
          EXPECT_EQ(std::memcmp(got.min.data(), want.min.data(), want.size() * sizeof(float)), 0);
          EXPECT_EQ(std::memcmp(got.max.data(), want.max.data(), want.size() * sizeof(float)), 0);
          EXPECT_EQ(active, want_active);
          EXPECT_EQ(std::memcmp(got_d, want_d, sizeof(want_d)), 0);
          EXPECT_EQ(std::memcmp(got_d2, want_d2, sizeof(want_d2)), 0);
          // Without the slope bounds: the same table and marks.
          std::vector<std::uint8_t> marks_only;
          const vismo::detail::BlockTable ranges =
              vismo::detail::survey_active_cells(f, block, levels, level_count, marks_only, nullptr, nullptr, threads, rows);
          EXPECT_EQ(std::memcmp(ranges.min.data(), want.min.data(), want.size() * sizeof(float)), 0);
          EXPECT_EQ(marks_only, want_active);
        }
  };
  check(unit, nullptr, nullptr);
  check(unit, vismo::detail::survey_rows_float, vismo::detail::box_differences_float);
  check(doubles, nullptr, nullptr);
  check(skipping, nullptr, nullptr);
  check(flipped, nullptr, nullptr);
  check(flipped, vismo::detail::survey_rows_float, vismo::detail::box_differences_float);
}

// A non-finite value stops the one-pass survey as it stops the table.
TEST(BlockTable, OnePassSurveyRejectsNonFiniteValues) {
  const vismo::Dims3 d{6, 5, 4};
  std::vector<float> v(static_cast<std::size_t>(d.x * d.y * d.z), 0.5f);
  v[static_cast<std::size_t>(2 + 6 * (3 + 5 * 1))] = std::numeric_limits<float>::quiet_NaN();
  const vismo::FieldView<float> f(v.data(), d, {0, 0, 0}, {1, 1, 1}, {}, "density");
  const float level = 0.5f;
  std::vector<std::uint8_t> active;
  float difference[3];
  EXPECT_THROW(vismo::detail::survey_active_cells(f, 2, &level, 1, active, difference, nullptr, 2), vismo::InvalidArgument);
}
