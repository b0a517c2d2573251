// A lattice march's adaptive steps (kernels/isosurface.hpp, iso_lattice_leap)
// at the kernel, against its fixed steps: every step that fixed stepping
// flags (a crossing, a near miss within the margin, the run's end), the
// leaping march flags too, from the same pair of samples, bit for bit, and
// it flags nothing else. What the resolve and the next run read is then the
// same, so the image is fixed stepping's in every block (tests
// test_decomposition and synthetic_spheres_lattice_leaps_* check the images).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "vismo/detail/block_table.hpp"
#include "vismo/detail/grid_access.hpp"
#include "vismo/detail/kernels/isosurface.hpp"
#include "vismo/detail/lane_ops_scalar.hpp"
#include "vismo/detail/ray_batch.hpp"
#include "vismo/detail/ray_queue.hpp"
#include "vismo/field.hpp"

namespace {

using S = vismo::detail::ScalarLaneOps;
using Batch = vismo::detail::RayBatch<1>;

constexpr int kNodes = 48;
// The cells from x = kWall to kWall + 1 hold a wall: the field climbs by
// kWallHeight across it, far faster than anywhere else. The runs leave it
// out, as block skipping leaves out cells whose bound the leaps do not use.
constexpr int kWall = 24;
constexpr float kWallHeight = 3.0f;

struct Field {
  std::vector<float> values;
  vismo::FieldView<float> view;
  float bound[3] = {0, 0, 0};  // largest neighbour differences outside the wall

  Field() : values(static_cast<std::size_t>(kNodes) * kNodes * kNodes) {
    for (int k = 0; k < kNodes; ++k)
      for (int j = 0; j < kNodes; ++j)
        for (int i = 0; i < kNodes; ++i) {
          const double wall = i <= kWall ? 0.0 : 1.0;
          values[static_cast<std::size_t>(i + kNodes * (j + kNodes * k))] =
              static_cast<float>(std::sin(0.21 * i) + std::cos(0.17 * j + 0.4) * std::sin(0.13 * k + 0.2 * i) +
                                 kWallHeight * wall);
        }
    view = vismo::FieldView<float>(values.data(), {kNodes, kNodes, kNodes});
    const int stride[3] = {1, kNodes, kNodes * kNodes};
    for (int k = 0; k < kNodes; ++k)
      for (int j = 0; j < kNodes; ++j)
        for (int i = 0; i < kNodes; ++i) {
          const int node[3] = {i, j, k};
          for (int a = 0; a < 3; ++a) {
            if (node[a] + 1 >= kNodes || (a == 0 && i == kWall)) continue;
            const std::size_t at = static_cast<std::size_t>(i + kNodes * (j + kNodes * k));
            bound[a] = std::max(bound[a], std::fabs(values[at + static_cast<std::size_t>(stride[a])] - values[at]));
          }
        }
  }
};

// A flagged step: its pair of samples, bitwise.
struct Event {
  float t_prev, f_prev, t, f;
  bool operator==(const Event& o) const { return std::memcmp(this, &o, sizeof o) == 0; }
};

struct March {
  std::vector<Event> events;
  std::size_t steps = 0;
};

// One ray through two runs, on either side of the wall: [start0, end0] and
// [start1, end1] along t, marched on its lattice as IsoSteps marches it.
template <bool kAdaptive>
March march(const vismo::detail::GridAccess<float>& g, const vismo::detail::IsoParams& iso, const float (&bound)[3],
            float margin, vismo::Vec3f origin, vismo::Vec3f direction, float dt, const float (&runs)[4]) {
  vismo::detail::ActiveGrid active;
  active.lattice = true;
  vismo::detail::RayQueue queue;
  queue.push_back(0, origin, direction, runs[0], runs[1], runs[3] + 4 * dt, dt, 0.0f);
  auto batch = std::make_unique<Batch>();
  std::size_t next = 0;
  batch->refill(queue, next);
  March m;
  for (int run = 0; run < 2;) {
    const std::size_t flagged = vismo::detail::kernels::iso_step<S, kAdaptive, true>(g, iso, bound, margin, *batch);
    ++m.steps;
    if (flagged == 0) continue;
    m.events.push_back({batch->t_prev[0], batch->f_prev[0], batch->t[0], batch->f[0]});
    if (!(batch->t[0] >= batch->t_end[0])) continue;
    if (++run == 1) vismo::detail::kernels::begin_next_run(active, *batch, 0, runs[2], runs[3], dt);
  }
  return m;
}

TEST(LatticeLeaps, FlagEveryStepFixedSteppingFlagsFromTheSameSamples) {
  const Field field;
  const vismo::detail::GridAccess<float> g = vismo::detail::make_grid_access(field.view);
  vismo::detail::IsoParams iso;
  iso.count = 3;
  iso.level[0] = -0.6f;
  iso.level[1] = 0.4f;
  iso.level[2] = 3.2f;
  std::mt19937 random(19);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::size_t rays = 0, fixed_steps = 0, leaping_steps = 0, near_misses = 0;
  // Margins wider than a step's change of the field: leaps must keep clear
  // of them, or they pass over the sample where a grazing ray turns away.
  for (const float margin : {0.0f, 0.05f, 0.3f}) {
    for (int r = 0; r < 400; ++r) {
      // From the low x side to the high one, through the wall.
      const vismo::Vec3f from{1.0f + 6.0f * unit(random), 2.0f + 43.0f * unit(random), 2.0f + 43.0f * unit(random)};
      const vismo::Vec3f to{40.0f + 6.0f * unit(random), 2.0f + 43.0f * unit(random), 2.0f + 43.0f * unit(random)};
      const vismo::Vec3f d = to - from;
      const float length = std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
      const vismo::Vec3f direction{d.x / length, d.y / length, d.z / length};
      const float step = 0.25f + 0.75f * unit(random);  // voxels; |direction| = 1 voxel per unit t
      // The runs end and start at the wall's cells, which they leave out;
      // the second starts a fraction of a step after the wall's far face.
      const float wall_lo = (static_cast<float>(kWall) - from.x) / direction.x;
      const float wall_hi = (static_cast<float>(kWall + 1) - from.x) / direction.x;
      const float runs[4] = {0.5f * unit(random), wall_lo - step * (1.0f + unit(random)),
                             wall_hi + step * unit(random), (to.x - from.x) / direction.x};
      const March fixed = march<false>(g, iso, field.bound, margin, from, direction, step, runs);
      const March leaping = march<true>(g, iso, field.bound, margin, from, direction, step, runs);
      ASSERT_EQ(leaping.events.size(), fixed.events.size()) << "ray " << r << ", margin " << margin;
      for (std::size_t e = 0; e < fixed.events.size(); ++e)
        ASSERT_TRUE(leaping.events[e] == fixed.events[e])
            << "ray " << r << ", margin " << margin << ", event " << e << ": fixed steps flag (" << fixed.events[e].t_prev
            << ", " << fixed.events[e].t << "), leaps (" << leaping.events[e].t_prev << ", " << leaping.events[e].t
            << ")";
      for (const Event& e : fixed.events)
        for (int k = 0; k < iso.count; ++k)
          near_misses += vismo::detail::kernels::turns_away<S>(e.f_prev, e.f, iso.level[k], margin) ? 1 : 0;
      ++rays;
      fixed_steps += fixed.steps;
      leaping_steps += leaping.steps;
    }
  }
  // The rays graze levels within the margins, and the leaps save steps.
  EXPECT_GT(near_misses, rays / 4);
  EXPECT_LT(static_cast<double>(leaping_steps), 0.8 * static_cast<double>(fixed_steps))
      << leaping_steps << " of " << fixed_steps << " steps";
}

}  // namespace
