// Compositing without MPI: run-length images, the operators, moments, and
// every strategy on an in-process group of threads against one process.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "distributed_fixture.hpp"
#include "thread_communicator.hpp"
#include "vismo/composite.hpp"
#include "vismo/detail/composite_operators.hpp"
#include "vismo/detail/sparse_image.hpp"
#include "vismo/statistics.hpp"
#include "../../src/composite/strategies.hpp"

namespace {

using namespace vismo;
using namespace vismo::detail;
using vismo::testing::compare_images;

constexpr float kInf = std::numeric_limits<float>::infinity();

// A layer where about `fill` of the pixels inside `bounds` show something.
Image random_layer(int w, int h, PixelRect bounds, double fill, unsigned seed) {
  Image img(w, h);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = bounds.y0; y < bounds.y1; ++y)
    for (int x = bounds.x0; x < bounds.x1; ++x) {
      if (u(rng) >= fill) continue;
      const std::size_t p = img.index(x, y);
      const float a = 0.05f + 0.95f * u(rng);
      for (int c = 0; c < 3; ++c) img.rgba()[4 * p + c] = a * u(rng);
      img.rgba()[4 * p + 3] = a;
      img.depth()[p] = 1.0f + 10.0f * u(rng);
    }
  return img;
}

LayerPixel pixel_at(const Image& img, std::size_t p) {
  return {img.rgba()[4 * p], img.rgba()[4 * p + 1], img.rgba()[4 * p + 2], img.rgba()[4 * p + 3], img.depth()[p]};
}

TEST(SparseImage, EncodeDecodeRoundTripOddImageSizes) {
  const Image layer = random_layer(37, 13, {3, 2, 31, 12}, 0.4, 1);
  const PixelRect region{1, 1, 35, 13};
  const SparseImage s = encode_layer(layer, region, {3, 2, 31, 12});
  EXPECT_EQ(s.size(), region.area());
  EXPECT_EQ(s.filled(), s.size());
  Image out(37, 13);
  decode_into(s, region, out, true);
  EXPECT_TRUE(compare_images(layer, out).bitwise());
}

TEST(SparseImage, BoundsLimitWhatIsRead) {
  // Pixels outside the bounds are taken as inactive even if set.
  Image layer = random_layer(20, 10, {0, 0, 20, 10}, 1.0, 2);
  const SparseImage s = encode_layer(layer, {0, 0, 20, 10}, {5, 3, 9, 6});
  EXPECT_EQ(s.active_count(), 4u * 3u);
  Image out(20, 10);
  decode_into(s, {0, 0, 20, 10}, out, true);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 20; ++x) {
      const bool inside = x >= 5 && x < 9 && y >= 3 && y < 6;
      EXPECT_EQ(out.alpha(out.index(x, y)) > 0, inside);
    }
}

TEST(SparseImage, BlankTilesCostOneRun) {
  const Image layer(2048, 1024);
  const SparseImage s = encode_layer(layer, {0, 0, 2048, 1024}, {0, 0, 2048, 1024});
  EXPECT_EQ(s.active_count(), 0u);
  EXPECT_EQ(s.runs().size(), 1u);
  EXPECT_LT(s.message_bytes(), 64u);
  // An empty rank's bounds: nothing is read at all.
  const SparseImage none = encode_layer(layer, {0, 0, 2048, 1024}, PixelRect{});
  EXPECT_EQ(none.runs().size(), 1u);
  EXPECT_EQ(none.runs()[0], 2048u * 1024u);
}

TEST(SparseImage, FullyActiveIsOneActiveRun) {
  const Image layer = random_layer(9, 7, {0, 0, 9, 7}, 2.0, 3);
  const SparseImage s = encode_layer(layer, {0, 0, 9, 7}, {0, 0, 9, 7});
  ASSERT_EQ(s.runs().size(), 2u);
  EXPECT_EQ(s.runs()[0], 0u);
  EXPECT_EQ(s.runs()[1], 63u);
}

TEST(SparseImage, SplitAtAnyCutsReassembles) {
  const Image layer = random_layer(23, 11, {0, 0, 23, 11}, 0.5, 4);
  const PixelRect region{0, 0, 23, 11};
  const SparseImage s = encode_layer(layer, region, region);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<std::int64_t> cuts;
    const int n = static_cast<int>(rng() % 6);
    for (int i = 0; i < n; ++i) cuts.push_back(static_cast<std::int64_t>(rng() % (s.size() + 1)));
    std::sort(cuts.begin(), cuts.end());
    const std::vector<SparseImage> parts = split_sparse_image(s, cuts);
    ASSERT_EQ(parts.size(), cuts.size() + 1);
    Image out(23, 11);
    std::int64_t expected_begin = 0;
    for (const SparseImage& p : parts) {
      EXPECT_EQ(p.begin(), expected_begin);
      EXPECT_EQ(p.filled(), p.size());
      expected_begin = p.end();
      decode_into(p, region, out, true);
    }
    EXPECT_EQ(expected_begin, s.size());
    EXPECT_TRUE(compare_images(layer, out).bitwise());
  }
}

TEST(SparseImage, SerializeRoundTripAndCorruptMessages) {
  const Image layer = random_layer(17, 5, {2, 1, 15, 5}, 0.3, 6);
  const SparseImage s = encode_layer(layer, {0, 0, 17, 5}, {2, 1, 15, 5});
  const ByteBuffer m = serialize_sparse_image(s);
  EXPECT_EQ(m.size(), s.message_bytes());
  const SparseImage back = deserialize_sparse_image(m);
  EXPECT_EQ(back.runs(), s.runs());
  ASSERT_EQ(back.active_count(), s.active_count());
  EXPECT_EQ(std::memcmp(back.pixels().data(), s.pixels().data(), s.active_count() * sizeof(LayerPixel)), 0);

  ByteBuffer truncated(m.begin(), m.end() - 3);
  EXPECT_THROW(deserialize_sparse_image(truncated), Error);
  ByteBuffer wrong_runs = m;
  wrong_runs[sizeof(std::uint32_t) + 4 * sizeof(std::int64_t)] = std::byte{0x7f};  // first run length
  EXPECT_THROW(deserialize_sparse_image(wrong_runs), Error);
  EXPECT_THROW(deserialize_sparse_image(ByteBuffer(3)), Error);
}

TEST(SparseImage, EmptyRangeAndBadRanges) {
  const SparseImage empty(5, 0);
  EXPECT_EQ(deserialize_sparse_image(serialize_sparse_image(empty)).size(), 0);
  EXPECT_THROW(SparseImage(-1, 3), InvalidArgument);
  SparseImage s(0, 3);
  s.append_inactive(2);
  EXPECT_THROW(s.append_inactive(2), InvalidArgument);
}

TEST(CompositeOperators, DepthKeepsNearestAndFrontOnTies) {
  const LayerPixel near{0.1f, 0.2f, 0.3f, 1.0f, 2.0f}, far{0.9f, 0.9f, 0.9f, 1.0f, 5.0f};
  EXPECT_EQ(composite_depth(near, far).r, near.r);
  EXPECT_EQ(composite_depth(far, near).r, near.r);
  const LayerPixel tie{0.5f, 0.5f, 0.5f, 1.0f, 2.0f};
  EXPECT_EQ(composite_depth(near, tie).r, near.r);
  EXPECT_EQ(composite_depth(tie, near).r, tie.r);
  const LayerPixel empty{};
  EXPECT_EQ(composite_depth(empty, far).r, far.r);
}

TEST(CompositeOperators, OverIsThePremultipliedBlendOfTheRenderer) {
  const LayerPixel front{0.2f, 0.1f, 0.05f, 0.4f, 3.0f}, back{0.5f, 0.6f, 0.7f, 0.9f, 7.0f};
  const LayerPixel o = composite_over(front, back);
  const float keep = 1.0f - 0.4f;
  EXPECT_EQ(o.r, 0.2f + keep * 0.5f);
  EXPECT_EQ(o.a, 0.4f + keep * 0.9f);
  EXPECT_EQ(o.depth, 3.0f);
  // An empty front passes the back through exactly; an opaque front hides it.
  const LayerPixel through = composite_over(LayerPixel{}, back);
  EXPECT_EQ(std::memcmp(&through, &back, sizeof back), 0);
  const LayerPixel opaque{0.3f, 0.3f, 0.3f, 1.0f, 1.0f};
  const LayerPixel hidden = composite_over(opaque, back);
  EXPECT_EQ(std::memcmp(&hidden, &opaque, sizeof opaque), 0);
}

TEST(CompositeSparse, EqualsDensePerPixelOperator) {
  for (CompositeOperator op : {CompositeOperator::depth, CompositeOperator::over}) {
    const Image a = random_layer(31, 9, {0, 0, 20, 9}, 0.5, 7), b = random_layer(31, 9, {10, 2, 31, 8}, 0.5, 8);
    const PixelRect region{0, 0, 31, 9};
    const SparseImage sa = encode_layer(a, region, region), sb = encode_layer(b, region, region);
    const SparseImage sc = composite_sparse(sa, sb, op);
    Image got(31, 9);
    decode_into(sc, region, got, true);
    for (std::size_t p = 0; p < a.pixel_count(); ++p) {
      const bool fa = is_active(a.alpha(p), a.depth()[p]), fb = is_active(b.alpha(p), b.depth()[p]);
      LayerPixel want{};
      if (fa && fb) want = composite_pixel(pixel_at(a, p), pixel_at(b, p), op);
      else if (fa) want = pixel_at(a, p);
      else if (fb) want = pixel_at(b, p);
      const LayerPixel g = pixel_at(got, p);
      EXPECT_EQ(std::memcmp(&g, &want, sizeof g), 0) << "pixel " << p << " op " << composite_operator_name(op);
    }
    // Only pixels active in both need the operator: the output is exactly their union.
    std::size_t union_count = 0;
    for (std::size_t p = 0; p < a.pixel_count(); ++p)
      union_count += is_active(a.alpha(p), a.depth()[p]) || is_active(b.alpha(p), b.depth()[p]);
    EXPECT_EQ(sc.active_count(), union_count);
  }
  EXPECT_THROW(composite_sparse(SparseImage(0, 4), SparseImage(0, 5), CompositeOperator::over), InvalidArgument);
}

TEST(Moments, MergeIsStableFarFromZero) {
  // Values 1e9 + small noise: a naive sum of squares loses every digit of
  // the variance; two passes per row and Chan merges keep it.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<double> grid(13 * 11 * 7);
  for (double& x : grid) x = 1e9 + noise(rng);
  const Moments m = field_moments(FieldView<double>(grid.data(), {13, 11, 7}, {}, {1, 1, 1}, {}, "far"));
  double gm = 0;
  for (double x : grid) gm += x;
  gm /= static_cast<double>(grid.size());
  double gm2 = 0;
  for (double x : grid) gm2 += (x - gm) * (x - gm);
  EXPECT_EQ(m.count, 13 * 11 * 7);
  EXPECT_NEAR(m.mean, gm, 1e-6);
  EXPECT_NEAR(m.variance(), 0.25, 0.05);
  EXPECT_NEAR(m.variance(), gm2 / static_cast<double>(grid.size()), 1e-6 * gm2 / static_cast<double>(grid.size()));
  // Merging two halves equals the whole.
  Moments a{5, 2.0, 10.0}, b{3, 6.0, 2.0};
  const Moments c = merge_moments(a, b);
  EXPECT_EQ(c.count, 8);
  EXPECT_DOUBLE_EQ(c.mean, 3.5);
  EXPECT_DOUBLE_EQ(c.m2, 10.0 + 2.0 + 16.0 * 15.0 / 8.0);
  EXPECT_EQ(merge_moments(Moments{}, b).mean, b.mean);
}

TEST(Moments, StridedViewsAndNonFiniteValues) {
  std::vector<float> data(6 * 5 * 4);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<float>(i % 7);
  // The interior 4x3x2 of a 6x5x4 array with one ghost layer.
  const FieldView<float> v(data.data(), {4, 3, 2}, {}, {1, 1, 1}, FieldLayout{1, {}}, "ghosted");
  double sum = 0;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) sum += v(i, j, k);
  EXPECT_EQ(field_moments(v).count, 24);
  EXPECT_DOUBLE_EQ(field_moments(v).mean, sum / 24.0);
  data[static_cast<std::size_t>(1 + 6 * (2 + 5 * 2))] = std::numeric_limits<float>::quiet_NaN();
  try {
    field_moments(v);
    FAIL() << "no throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("field 'ghosted' has a non-finite value at node (0, 1, 1)"), std::string::npos)
        << e.what();
  }
}

TEST(Statistics, LevelIsMeanPlusSigmas) {
  Scene s;
  s.isosurfaces.push_back({0.0, {}, 1.0f, LevelStatistic{4.0}});
  s.isosurfaces.push_back({0.25});
  const Scene r = resolve_level_statistics(s, Moments{100, 2.0, 100.0 * 9.0});
  EXPECT_DOUBLE_EQ(r.isosurfaces[0].level, 2.0 + 4.0 * 3.0);
  EXPECT_FALSE(r.isosurfaces[0].statistic.has_value());
  EXPECT_EQ(r.isosurfaces[1].level, 0.25);
  s.isosurfaces[0].statistic->sigmas = std::numeric_limits<double>::infinity();
  EXPECT_THROW(resolve_level_statistics(s, Moments{1, 0, 0}), InvalidArgument);
}

TEST(BlockCache, ReusesFreedBlocksAndReleasesThem) {
  { ByteBuffer big(std::size_t{3} << 20); big[0] = std::byte{1}; }
  release_composite_buffers();
  EXPECT_EQ(detail::BlockCache::cached_bytes(), 0u);
  const std::byte* first = nullptr;
  {
    ByteBuffer a(std::size_t{3} << 20);
    first = a.data();
  }
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_GE(detail::BlockCache::cached_bytes(), std::size_t{3} << 20);
  ByteBuffer b(std::size_t{2} << 20);  // fits the freed block (not more than twice its size)
  EXPECT_EQ(b.data(), first);
#endif
  (void)first;
}

// A block smaller than a huge page (the survey's tables and marks) keeps
// what it asked for, in small pages: a huge page each would hold 2 MiB.
TEST(BlockCache, KeepsASmallBlockAtItsOwnSize) {
  release_composite_buffers();
  constexpr std::size_t kSmall = 300 << 10;
  { ByteBuffer small(kSmall); small[0] = std::byte{1}; }
#if !defined(__SANITIZE_ADDRESS__)
  EXPECT_GE(detail::BlockCache::cached_bytes(), kSmall);
  EXPECT_LT(detail::BlockCache::cached_bytes(), kSmall + (std::size_t{64} << 10));
#endif
  release_composite_buffers();
}

TEST(RadixK, FactorsDivideTheRankCount) {
  EXPECT_EQ(detail::radix_k_factors(1, 4), std::vector<int>{});
  EXPECT_EQ(detail::radix_k_factors(8, 4), (std::vector<int>{4, 2}));
  EXPECT_EQ(detail::radix_k_factors(8, 8), (std::vector<int>{8}));
  EXPECT_EQ(detail::radix_k_factors(6, 4), (std::vector<int>{3, 2}));
  EXPECT_EQ(detail::radix_k_factors(5, 4), (std::vector<int>{5}));
  EXPECT_EQ(detail::radix_k_factors(12, 4), (std::vector<int>{4, 3}));
  EXPECT_EQ(detail::radix_k_factors(14, 4), (std::vector<int>{2, 7}));
}

TEST(Agreement, SerialCommunicatorNamesRankZero) {
  SerialCommunicator comm;
  try {
    run_collectively(comm, [] { throw InvalidArgument("field 'x' has null data"); });
    FAIL() << "no throw";
  } catch (const CollectiveError& e) {
    EXPECT_STREQ(e.what(), "rank 0 of 1: field 'x' has null data");
    EXPECT_EQ(e.failing_rank(), 0);
  }
  EXPECT_NO_THROW(run_collectively(comm, [] {}));
}

TEST(RenderDistributed, SerialCommunicatorEqualsRenderBlocks) {
  vismo::testing::GlobalField field(33, 17, 17);
  const auto d = vismo::testing::decompose(field, 2, 1, vismo::testing::Deal::one_box_per_rank);
  const auto blocks = vismo::testing::all_blocks(field, d);
  for (bool translucent : {false, true}) {
    const Scene scene = vismo::testing::test_scene(translucent, 48, 24);
    SerialCommunicator comm;
    const DistributedRenderResult got = render_distributed(comm, blocks, scene);
    const RenderResult want = render_blocks(blocks, scene);
    EXPECT_TRUE(compare_images(got.image, want.image).bitwise());
    EXPECT_EQ(got.stats.ranks, 1);
    EXPECT_EQ(got.stats.blocks, 2);
  }
}

// Every strategy, rank counts 1..8, both operators, on threads.
class ThreadedStrategies : public ::testing::TestWithParam<int> {};

TEST_P(ThreadedStrategies, MatchSingleProcess) {
  const int ranks = GetParam();
  vismo::testing::GlobalField field(41, 21, 19);
  for (bool translucent : {false, true}) {
    const auto deal = translucent ? vismo::testing::Deal::one_box_per_rank : vismo::testing::Deal::scattered;
    const auto d = vismo::testing::decompose(field, ranks, 3, deal);
    const Scene scene = vismo::testing::test_scene(translucent, 45, 23);
    const RenderResult want = render_blocks(vismo::testing::all_blocks(field, d), scene);
    for (CompositeStrategy strategy : vismo::testing::every_strategy()) {
      CompositeOptions options;
      options.strategy = strategy;
      options.image_on_every_rank = true;
      vismo::testing::ThreadGroup group(ranks);
      std::vector<Image> images(static_cast<std::size_t>(ranks));
      group.run([&](Communicator& comm) {
        images[static_cast<std::size_t>(comm.rank())] =
            render_distributed(comm, vismo::testing::blocks_of(field, d, comm.rank()), scene, options).image;
      });
      for (int r = 0; r < ranks; ++r) {
        const auto diff = compare_images(images[static_cast<std::size_t>(r)], want.image);
        if (translucent) {
          EXPECT_LE(diff.max_rgba, 1.0f / 255.0f) << composite_strategy_name(strategy) << " rank " << r;
          EXPECT_EQ(diff.depth_mismatches, 0u) << composite_strategy_name(strategy) << " rank " << r;
        } else {
          EXPECT_TRUE(diff.bitwise()) << composite_strategy_name(strategy) << " rank " << r << ": "
                                      << diff.rgba_mismatches << " rgba, " << diff.depth_mismatches << " depth";
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(OddProcessCounts, ThreadedStrategies, ::testing::Values(1, 2, 3, 4, 5, 6, 7, 8));

}  // namespace
