// RayBatch<N> compaction and refill at awkward batch sizes and storages: survivors keep order and every
// field, refilled lanes take queue rays in order with the documented initial marching state.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "vismo/detail/ray_batch.hpp"
#include "vismo/detail/ray_fields.hpp"
#include "vismo/detail/ray_queue.hpp"

namespace {

using vismo::detail::RayBatch;
using vismo::detail::RayQueue;

// Visiting order of RayBatch::for_each_field, for readable failure messages only.
const char* const kFieldNames[] = {"ox", "oy", "oz", "dx",         "dy",    "dz", "t_exit", "pixel",
                                   "t_end", "dt", "t_base", "t_stop", "t", "f", "step_index", "state",
                                   "r",  "g",  "b",  "a",          "depth", "nx", "ny",     "nz"};

std::string field_name(std::size_t k) {
  return k < std::size(kFieldNames) ? kFieldNames[k] : "field #" + std::to_string(k);
}

// Every lane of every per-lane array as doubles (exact for int32 and float), in visiting order,
// so that two states of a batch can be compared field by field without naming each member.
struct Snapshot {
  std::vector<std::vector<double>> fields;
  std::size_t size = 0;
  std::size_t state_field = 0;
};

template <std::size_t N>
Snapshot snapshot(RayBatch<N>& batch) {
  Snapshot s;
  s.size = batch.size;
  batch.for_each_field([&](auto* field) {
    if (static_cast<const void*>(field) == static_cast<const void*>(batch.state))
      s.state_field = s.fields.size();
    s.fields.emplace_back(field, field + RayBatch<N>::kPadded);
  });
  return s;
}

// A value no other (field, lane) pair has and no refill or initial state produces (integral, >= 1024).
double distinct_value(std::size_t field, std::size_t lane) {
  return 1024.0 * static_cast<double>(field + 1) + lane;
}

// Gives every lane of every array its own value; `size` lanes are live.
template <std::size_t N>
void fill_distinct(RayBatch<N>& batch, std::size_t size) {
  std::size_t k = 0;
  batch.for_each_field([&](auto* field) {
    using T = std::remove_pointer_t<decltype(field)>;
    for (std::size_t i = 0; i < RayBatch<N>::kPadded; ++i) field[i] = static_cast<T>(distinct_value(k, i));
    ++k;
  });
  batch.size = size;
  std::fill(batch.state, batch.state + RayBatch<N>::kPadded, vismo::detail::kLaneLive);
}

// The value of queue field `field` (1 = ox ... 11 = t_base, in RayQueue order: ox, oy, oz, dx, dy, dz,
// t_start, t_end, t_exit, dt, t_base) of ray q: distinct per field and ray, and never integral, so it
// cannot be confused with distinct_value() or an initial state.
double queue_value(int field, std::size_t q) { return 1024.0 * (field + 1) + static_cast<double>(q) + 0.25; }

RayQueue make_queue(std::size_t rays) {
  RayQueue queue;
  for (std::size_t q = 0; q < rays; ++q) {
    const auto v = [&](int k) { return static_cast<float>(queue_value(k, q)); };
    // pixels are integers: not queue_value()
    queue.push_back(static_cast<std::int32_t>(7 + 3 * q), {v(1), v(2), v(3)}, {v(4), v(5), v(6)}, v(7), v(8), v(9),
                    v(10), v(11));
  }
  return queue;
}

std::int32_t queue_pixel(std::size_t q) { return static_cast<std::int32_t>(7 + 3 * q); }

// Lane `lane` must hold ray q of make_queue() with the documented fresh marching state.
template <std::size_t N>
void expect_fresh_ray(const RayBatch<N>& b, std::size_t lane, std::size_t q) {
  SCOPED_TRACE("lane " + std::to_string(lane) + " <- queue ray " + std::to_string(q));
  EXPECT_EQ(b.pixel[lane], queue_pixel(q));
  // Copied from the queue (t_start is not: it decides t).
  const float* copied[] = {b.ox, b.oy, b.oz, b.dx, b.dy, b.dz, b.t_end, b.t_exit, b.dt, b.t_base};
  const int queue_field[] = {1, 2, 3, 4, 5, 6, 8, 9, 10, 11};
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(copied[k][lane], static_cast<float>(queue_value(queue_field[k], q))) << "queue field " << queue_field[k];
  // The first step then lands exactly on the start of the first active run;
  // a NaN value marks "no earlier sample" (every crossing test with it is false).
  const float t_start = static_cast<float>(queue_value(7, q));
  EXPECT_EQ(b.t[lane], t_start - b.dt[lane]);
  EXPECT_TRUE(std::isnan(b.f[lane]));
  EXPECT_EQ(b.state[lane], vismo::detail::kLaneLive);
  EXPECT_EQ(b.r[lane], 0.0f);
  EXPECT_EQ(b.g[lane], 0.0f);
  EXPECT_EQ(b.b[lane], 0.0f);
  EXPECT_EQ(b.a[lane], 0.0f);
  EXPECT_EQ(b.depth[lane], std::numeric_limits<float>::infinity());
  EXPECT_EQ(b.nx[lane], 0.0f);
  EXPECT_EQ(b.ny[lane], 0.0f);
  EXPECT_EQ(b.nz[lane], 0.0f);
}

// Lanes past size() are read by SIMD kernels (batches are padded, no remainder loops), so they must
// hold values whose samples stay in bounds: finite geometry and marching state, a valid pixel.
template <std::size_t N>
void expect_padding_in_bounds(const RayBatch<N>& b, std::int32_t pixel_limit) {
  for (std::size_t i = b.size; i < RayBatch<N>::kPadded; ++i) {
    SCOPED_TRACE("padding lane " + std::to_string(i));
    EXPECT_GE(b.pixel[i], 0);
    EXPECT_LT(b.pixel[i], pixel_limit);
    // f may be NaN (a lane refilled, then removed): it is never used to address memory.
    for (const float* f : {b.ox, b.oy, b.oz, b.dx, b.dy, b.dz, b.t_end, b.t_exit, b.dt, b.t_base, b.t})
      EXPECT_TRUE(std::isfinite(f[i]));
  }
}

enum class Survivors { none, all, alternating, random };

std::vector<bool> survivor_mask(Survivors pattern, std::size_t size, std::mt19937& rng) {
  std::vector<bool> keep(size);
  for (std::size_t i = 0; i < size; ++i) {
    switch (pattern) {
      case Survivors::none: keep[i] = false; break;
      case Survivors::all: keep[i] = true; break;
      case Survivors::alternating: keep[i] = i % 2 == 0; break;
      case Survivors::random: keep[i] = std::bernoulli_distribution(0.5)(rng); break;
    }
  }
  return keep;
}

// A batch of Size::value rays in storage for Size::storage.
template <class Size>
class RayBatchTest : public ::testing::Test {
 protected:
  static constexpr std::size_t kBatchSize = Size::value;
  using Batch = RayBatch<Size::storage>;
  // Batches are tens of kilobytes: keep them off the test's stack.
  std::unique_ptr<Batch> batch_ = [] {
    auto batch = std::make_unique<Batch>();
    batch->capacity = kBatchSize;
    return batch;
  }();
  std::mt19937 rng_{20240611u + static_cast<unsigned>(kBatchSize)};

  // Marks lanes finished per `pattern`, removes them, and checks that the survivors are exactly the
  // kept lanes in their old order with every field intact.
  void check_remove_finished(Survivors pattern) {
    Batch& b = *batch_;
    fill_distinct(b, kBatchSize);
    const std::vector<bool> keep = survivor_mask(pattern, kBatchSize, rng_);
    for (std::size_t i = 0; i < kBatchSize; ++i)
      b.state[i] = keep[i] ? vismo::detail::kLaneLive : vismo::detail::kLaneFinished;
    const Snapshot before = snapshot(b);

    const std::size_t removed = b.remove_finished();

    std::vector<std::size_t> kept_lanes;
    for (std::size_t i = 0; i < kBatchSize; ++i)
      if (keep[i]) kept_lanes.push_back(i);
    EXPECT_EQ(removed, kBatchSize - kept_lanes.size());
    ASSERT_EQ(b.size, kept_lanes.size());
    const Snapshot after = snapshot(b);
    for (std::size_t k = 0; k < after.fields.size(); ++k)
      for (std::size_t j = 0; j < kept_lanes.size(); ++j)
        ASSERT_EQ(after.fields[k][j], before.fields[k][kept_lanes[j]])
            << field_name(k) << " of survivor " << j << " (was lane " << kept_lanes[j] << ")";
    expect_padding_finite_after_distinct_fill(b);
  }

  // After fill_distinct() every value is finite and integral, and pixels (field k) are below
  // distinct_value(k + 1, 0).
  void expect_padding_finite_after_distinct_fill(const Batch& b) {
    const std::size_t pixel_field = static_cast<std::size_t>(
        std::find(std::begin(kFieldNames), std::end(kFieldNames), std::string("pixel")) - std::begin(kFieldNames));
    expect_padding_in_bounds(b, static_cast<std::int32_t>(distinct_value(pixel_field + 1, 0)));
  }
};

template <std::size_t kStorage, std::size_t kCapacity = kStorage>
struct SizeT {
  static constexpr std::size_t storage = kStorage;
  static constexpr std::size_t value = kCapacity;
};
// The marchers' storages (vismo::detail::kBatchStorages) filled whole and
// to fewer lanes, as the batch sizes other than theirs fill them, and
// storages whose lanes are padded (1 to one vector, 255 to 256).
using BatchSizes = ::testing::Types<SizeT<256>, SizeT<256, 1>, SizeT<256, 3>, SizeT<256, 255>, SizeT<1024>,
                                    SizeT<1024, 257>, SizeT<1>, SizeT<255>>;

class BatchSizeNames {
 public:
  template <class T>
  static std::string GetName(int) {
    return "N" + std::to_string(T::value) +
           (T::storage == T::value ? "" : "_of" + std::to_string(T::storage));
  }
};
TYPED_TEST_SUITE(RayBatchTest, BatchSizes, BatchSizeNames);

TYPED_TEST(RayBatchTest, ForEachFieldVisitsEveryPerLaneArray) {
  // If a member is added without being visited, compaction would silently drop it. The visited
  // arrays, the three transient arrays a step rewrites (t_prev, f_prev, event_lane) and the two
  // counters (event_count, size) must account for the whole object, up to its 64-byte alignment.
  std::size_t visited_bytes = 0, arrays = 0;
  this->batch_->for_each_field([&](auto* field) {
    visited_bytes += sizeof(*field) * TestFixture::Batch::kPadded;
    ++arrays;
  });
  const std::size_t transient_bytes = 3 * 4 * TestFixture::Batch::kPadded;
  const std::size_t accounted = visited_bytes + transient_bytes + 2 * sizeof(std::size_t);
  EXPECT_EQ(sizeof(typename TestFixture::Batch), (accounted + 63) / 64 * 64);
  EXPECT_EQ(arrays, std::size(kFieldNames));
  EXPECT_EQ(TestFixture::Batch::kPadded % vismo::detail::kMaxSimdLanes, 0u);
  EXPECT_GE(TestFixture::Batch::kPadded, TestFixture::kBatchSize);
}

TYPED_TEST(RayBatchTest, NewBatchIsEmptyWithZeroedInBoundsLanes) {
  const auto& b = *this->batch_;
  EXPECT_EQ(b.size, 0u);
  for (std::size_t i = 0; i < TestFixture::Batch::kPadded; ++i) {
    EXPECT_EQ(b.pixel[i], 0);
    EXPECT_EQ(b.depth[i], std::numeric_limits<float>::infinity());
  }
  expect_padding_in_bounds(b, 1);
}

TYPED_TEST(RayBatchTest, RemoveFinishedWithNoSurvivorsEmptiesBatch) {
  this->check_remove_finished(Survivors::none);
}
TYPED_TEST(RayBatchTest, RemoveFinishedWithAllSurvivorsChangesNothing) {
  this->check_remove_finished(Survivors::all);
}
TYPED_TEST(RayBatchTest, RemoveFinishedWithAlternatingSurvivorsKeepsOrderAndFields) {
  this->check_remove_finished(Survivors::alternating);
}
TYPED_TEST(RayBatchTest, RemoveFinishedWithRandomSurvivorsKeepsOrderAndFields) {
  for (int round = 0; round < 20; ++round) {
    SCOPED_TRACE("round " + std::to_string(round));
    this->check_remove_finished(Survivors::random);
  }
}

TYPED_TEST(RayBatchTest, RemoveFinishedIgnoresLanesPastSize) {
  // Padding lanes may hold stale "finished" flags; only [0, size) counts.
  auto& b = *this->batch_;
  const std::size_t live = TestFixture::kBatchSize / 2;
  fill_distinct(b, live);
  std::fill(b.state + live, b.state + TestFixture::Batch::kPadded, vismo::detail::kLaneFinished);
  EXPECT_EQ(b.remove_finished(), 0u);
  EXPECT_EQ(b.size, live);
}

TYPED_TEST(RayBatchTest, RefillEmptyBatchTakesQueueRaysInOrderWithFreshState) {
  constexpr std::size_t kN = TestFixture::kBatchSize;
  auto& b = *this->batch_;
  fill_distinct(b, 0);  // stale values everywhere: refill must overwrite every field it hands out
  const RayQueue queue = make_queue(2 * kN + 5);
  std::size_t next = 0;
  EXPECT_EQ(b.refill(queue, next), kN);
  EXPECT_EQ(next, kN);
  ASSERT_EQ(b.size, kN);
  for (std::size_t i = 0; i < kN; ++i) expect_fresh_ray(b, i, i);
  // No field of a refilled lane may keep its stale value (catches a field added but not reset).
  const Snapshot s = snapshot(b);
  for (std::size_t k = 0; k < s.fields.size(); ++k)
    for (std::size_t i = 0; i < kN; ++i)
      if (k != s.state_field) {
        ASSERT_NE(s.fields[k][i], distinct_value(k, i)) << field_name(k) << " lane " << i;
      }
}

TYPED_TEST(RayBatchTest, RefillFullBatchTakesNothing) {
  constexpr std::size_t kN = TestFixture::kBatchSize;
  auto& b = *this->batch_;
  fill_distinct(b, kN);
  const Snapshot before = snapshot(b);
  const RayQueue queue = make_queue(10);
  std::size_t next = 3;
  EXPECT_EQ(b.refill(queue, next), 0u);
  EXPECT_EQ(next, 3u);
  EXPECT_EQ(snapshot(b).fields, before.fields);
}

TYPED_TEST(RayBatchTest, RefillFromExhaustedQueueTakesNothing) {
  auto& b = *this->batch_;
  const RayQueue queue = make_queue(4);
  std::size_t next = 4;
  const Snapshot before = snapshot(b);
  EXPECT_EQ(b.refill(queue, next), 0u);
  EXPECT_EQ(next, 4u);
  EXPECT_EQ(b.size, 0u);
  EXPECT_EQ(snapshot(b).fields, before.fields);
  const RayQueue empty;
  next = 0;
  EXPECT_EQ(b.refill(empty, next), 0u);
  EXPECT_EQ(next, 0u);
}

TYPED_TEST(RayBatchTest, PartialRefillWhenQueueRunsShort) {
  constexpr std::size_t kN = TestFixture::kBatchSize;
  auto& b = *this->batch_;
  // Start mid-queue with fewer rays left than the batch has room for (N = 1: none left after one).
  const std::size_t start = 2, left = kN > 1 ? kN - 1 - kN / 3 : 1;
  const RayQueue queue = make_queue(start + left);
  std::size_t next = start;
  EXPECT_EQ(b.refill(queue, next), left);
  EXPECT_EQ(next, start + left);
  ASSERT_EQ(b.size, left);
  for (std::size_t i = 0; i < left; ++i) expect_fresh_ray(b, i, start + i);
  expect_padding_in_bounds(b, queue_pixel(queue.size()));
  EXPECT_EQ(b.refill(queue, next), 0u);
  EXPECT_EQ(b.size, left);
}

TYPED_TEST(RayBatchTest, RefillAppendsAfterLiveLanesWithoutTouchingThem) {
  constexpr std::size_t kN = TestFixture::kBatchSize;
  auto& b = *this->batch_;
  const std::size_t live = kN / 2;  // 0 for N = 1
  fill_distinct(b, live);
  const Snapshot before = snapshot(b);
  const RayQueue queue = make_queue(3 * kN);
  std::size_t next = kN;
  EXPECT_EQ(b.refill(queue, next), kN - live);
  EXPECT_EQ(next, kN + (kN - live));
  ASSERT_EQ(b.size, kN);
  const Snapshot after = snapshot(b);
  for (std::size_t k = 0; k < after.fields.size(); ++k)
    for (std::size_t i = 0; i < live; ++i)
      ASSERT_EQ(after.fields[k][i], before.fields[k][i]) << field_name(k);
  for (std::size_t i = live; i < kN; ++i) expect_fresh_ray(b, i, kN + (i - live));
}

TYPED_TEST(RayBatchTest, CompactKeepsSurvivorsThenRefillsInQueueOrder) {
  constexpr std::size_t kN = TestFixture::kBatchSize;
  for (Survivors pattern : {Survivors::none, Survivors::all, Survivors::alternating, Survivors::random}) {
    SCOPED_TRACE("survivor pattern " + std::to_string(static_cast<int>(pattern)));
    auto& b = *this->batch_;
    b.clear();
    const RayQueue queue = make_queue(kN + kN / 2 + 1);
    std::size_t next = 0;
    ASSERT_EQ(b.refill(queue, next), kN);
    // Marching changes the state; give survivors recognisable colours so we can tell they were kept.
    for (std::size_t i = 0; i < kN; ++i) b.r[i] = static_cast<float>(i) + 0.5f;
    const std::vector<bool> keep = survivor_mask(pattern, kN, this->rng_);
    std::vector<std::size_t> kept_lanes;
    for (std::size_t i = 0; i < kN; ++i) {
      b.state[i] = keep[i] ? vismo::detail::kLaneLive : vismo::detail::kLaneFinished;
      if (keep[i]) kept_lanes.push_back(i);
    }
    const std::size_t room = kN - kept_lanes.size(), left = queue.size() - next;
    const std::size_t expected_take = std::min(room, left);

    EXPECT_EQ(b.compact(queue, next), expected_take);
    EXPECT_EQ(next, kN + expected_take);
    ASSERT_EQ(b.size, kept_lanes.size() + expected_take);
    for (std::size_t j = 0; j < kept_lanes.size(); ++j) {
      EXPECT_EQ(b.pixel[j], queue_pixel(kept_lanes[j]));
      EXPECT_EQ(b.r[j], static_cast<float>(kept_lanes[j]) + 0.5f);
      EXPECT_EQ(b.state[j], vismo::detail::kLaneLive);
    }
    for (std::size_t j = kept_lanes.size(); j < b.size; ++j)
      expect_fresh_ray(b, j, kN + (j - kept_lanes.size()));
    expect_padding_in_bounds(b, queue_pixel(queue.size()));
  }
}

TYPED_TEST(RayBatchTest, RandomCompactionSequenceMatchesModelQueue) {
  // Many rounds of "some lanes finish, compact": the batch must always hold, in order, the rays a simple
  // list model holds, and padding lanes must stay valid rays.
  constexpr std::size_t kN = TestFixture::kBatchSize;
  auto& b = *this->batch_;
  const RayQueue queue = make_queue(8 * kN + 13);
  std::size_t next = 0;
  std::vector<std::size_t> model;  // queue index of the ray in each live lane
  b.refill(queue, next);
  for (std::size_t q = 0; q < b.size; ++q) model.push_back(q);
  std::size_t model_next = b.size;
  for (int round = 0; round < 200 && b.size > 0; ++round) {
    std::vector<std::size_t> survivors;
    for (std::size_t i = 0; i < b.size; ++i) {
      const bool finish = std::bernoulli_distribution(0.3)(this->rng_);
      b.state[i] = finish ? vismo::detail::kLaneFinished : vismo::detail::kLaneLive;
      if (!finish) survivors.push_back(model[i]);
    }
    b.compact(queue, next);
    model = survivors;
    while (model.size() < kN && model_next < queue.size()) model.push_back(model_next++);
    ASSERT_EQ(next, model_next) << "round " << round;
    ASSERT_EQ(b.size, model.size()) << "round " << round;
    for (std::size_t i = 0; i < b.size; ++i)
      ASSERT_EQ(b.pixel[i], queue_pixel(model[i])) << "round " << round;
    expect_padding_in_bounds(b, queue_pixel(queue.size()));
  }
  EXPECT_EQ(next, queue.size());
}

TYPED_TEST(RayBatchTest, ClearResetsSizeAndEveryLane) {
  auto& b = *this->batch_;
  fill_distinct(b, TestFixture::kBatchSize);
  b.clear();
  EXPECT_EQ(b.size, 0u);
  const Snapshot s = snapshot(b);
  for (std::size_t k = 0; k < s.fields.size(); ++k)
    for (double v : s.fields[k])
      ASSERT_EQ(v, field_name(k) == "depth" ? std::numeric_limits<double>::infinity() : 0.0) << field_name(k);
}

// The field lists must name every field the structures declare: a field
// added to a structure but not to its list would be left behind by every
// copy, compaction and refill. Lane arrays have no padding between them, so
// the visited arrays' sizes add up to the structure's exactly when none is missing.
template <class Visit, class Rays>
std::size_t visited_bytes(Visit&& visit_fields, Rays& rays) {
  std::size_t bytes = 0;
  visit_fields([&](auto& field) { bytes += sizeof(field); }, rays);
  return bytes;
}

TEST(RayFields, TheListsNameEveryDeclaredField) {
  using Lanes = vismo::detail::LaneArrays<vismo::detail::kMaxSimdLanes>;
  vismo::detail::RaySegment<Lanes> segment{};
  vismo::detail::QueuedRayFields<Lanes> queued{};
  EXPECT_EQ(visited_bytes([](auto&& v, auto& r) { vismo::detail::for_each_segment_field(v, r); }, segment), sizeof(segment));
  EXPECT_EQ(visited_bytes([](auto&& v, auto& r) { vismo::detail::for_each_queued_field(v, r); }, queued), sizeof(queued));
}

TEST(RayFields, RefillCopiesEveryQueuedField) {
  const RayQueue queue = make_queue(40);
  auto batch = std::make_unique<RayBatch<16>>();
  std::size_t next = 5;
  batch->refill(queue, next);
  ASSERT_EQ(batch->size, 16u);
  std::size_t fields = 0;
  vismo::detail::for_each_queued_field(
      [&](const auto& from, const auto& to) {
        for (std::size_t lane = 0; lane < 16; ++lane) ASSERT_EQ(to[lane], from[5 + lane]) << "field " << fields;
        ++fields;
      },
      queue, *batch);
  EXPECT_EQ(fields, 12u);
}

}  // namespace
