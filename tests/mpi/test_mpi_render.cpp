// Distributed rendering under mpirun: composited images equal one process
// rendering every block (bitwise for depth compositing, within 1/255 for
// ordered "over"), for every strategy, decompositions along one, two and
// three axes, odd image sizes, ranks that show nothing or hold nothing; global
// statistics; and errors that reach every rank instead of hanging.
#include <gtest/gtest.h>

#include <cstring>
#include <iostream>
#include <limits>
#include <memory>

#include "../decomposition_fixture.hpp"
#include "distributed_fixture.hpp"
#include "vismo/composite.hpp"
#include "mpi_test_main.hpp"
#include "vismo/mpi/communicator.hpp"
#include "vismo/statistics.hpp"

namespace {

using namespace vismo;
using vismo::testing::compare_images;
using vismo::testing::Deal;
using vismo::testing::decompose;
using vismo::testing::GlobalField;

MpiCommunicator* g_comm = nullptr;
Communicator& comm() { return *g_comm; }
int rank() { return g_comm->rank(); }
int ranks() { return g_comm->size(); }

const char* deal_name(Deal d) {
  switch (d) {
    case Deal::one_box_per_rank: return "one box per rank";
    case Deal::two_blocks_per_rank: return "two blocks per rank";
    case Deal::root_without_data: return "rank 0 without data";
    case Deal::scattered: return "scattered blocks";
  }
  return "?";
}

// Renders distributed and, on the ranks that get the image, compares it
// with one process rendering every block.
void expect_matches_single_process(const GlobalField& field, int axes, Deal deal, const Scene& scene,
                                   CompositeStrategy strategy, bool on_every_rank = false) {
  const auto d = decompose(field, ranks(), axes, deal);
  CompositeOptions options;
  options.strategy = strategy;
  options.image_on_every_rank = on_every_rank;
  const DistributedRenderResult got =
      render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene, options);
  const bool translucent = got.composite.op == CompositeOperator::over;
  if (rank() != 0 && !on_every_rank) {
    EXPECT_EQ(got.image.width(), 0);
    return;
  }
  const RenderResult want = render_blocks(vismo::testing::all_blocks(field, d), scene);
  const auto diff = compare_images(got.image, want.image);
  const std::string what = std::string(composite_strategy_name(strategy)) + ", " + std::to_string(axes) +
                           " axes, " + deal_name(deal) + ", " + std::to_string(scene.width) + "x" +
                           std::to_string(scene.height) + ", rank " + std::to_string(rank());
  if (translucent) {
    EXPECT_LE(diff.max_rgba, 1.0f / 255.0f) << what;
    EXPECT_EQ(diff.depth_mismatches, 0u) << what;
  } else {
    EXPECT_TRUE(diff.bitwise()) << what << ": " << diff.rgba_mismatches << " rgba and " << diff.depth_mismatches
                                << " depth values differ";
  }
  EXPECT_EQ(got.stats.ranks, ranks());
}

// Every rank's `text`, so that rank 0 can check they agree.
std::vector<std::string> gather_strings(const std::string& text) {
  ByteBuffer mine(text.size());
  std::memcpy(mine.data(), text.data(), text.size());
  std::vector<std::string> out;
  for (const ByteBuffer& b : comm().allgather(mine)) out.emplace_back(reinterpret_cast<const char*>(b.data()), b.size());
  return out;
}

TEST(DepthCompositing, MatchesSingleProcessBitwise) {
  const GlobalField field(41, 23, 19);
  const Scene scene = vismo::testing::test_scene(false, 61, 29);
  for (int axes : {1, 2, 3})
    for (Deal deal : {Deal::one_box_per_rank, Deal::two_blocks_per_rank, Deal::scattered})
      for (CompositeStrategy s : vismo::testing::every_strategy())
        expect_matches_single_process(field, axes, deal, scene, s);
}

// Bands of rows (options.band_rows) composited one after the other give
// the image composited whole, bit for bit, opaque or translucent, for every
// strategy and layout, with bands that do not divide the image; the
// compositing region is the same.
TEST(Bands, CompositedBandByBandEqualTheWholeImageBitwise) {
  const GlobalField field(41, 23, 19);
  for (const bool translucent : {false, true}) {
    Scene scene = vismo::testing::test_scene(translucent, 61, 29);
    for (int axes : {1, 3})
      for (Deal deal : {Deal::one_box_per_rank, Deal::root_without_data, Deal::scattered}) {
        if (translucent && deal == Deal::scattered) continue;  // "over" needs a box per rank
        const auto d = decompose(field, ranks(), axes, deal);
        const std::vector<AnyField> blocks = vismo::testing::blocks_of(field, d, rank());
        for (CompositeStrategy s : vismo::testing::every_strategy()) {
          CompositeOptions options;
          options.strategy = s;
          scene.options.band_rows = 0;
          const DistributedRenderResult whole = render_distributed(comm(), blocks, scene, options);
          for (const int rows : {1, 5, 16}) {
            scene.options.band_rows = rows;
            const DistributedRenderResult banded = render_distributed(comm(), blocks, scene, options);
            const std::string what = std::string(composite_strategy_name(s)) + ", " + std::to_string(axes) +
                                     " axes, " + deal_name(deal) + (translucent ? ", over" : ", depth") + ", " +
                                     std::to_string(rows) + " rows a band, rank " + std::to_string(rank());
            EXPECT_EQ(banded.composite.region.y0, whole.composite.region.y0) << what;
            EXPECT_EQ(banded.composite.region.y1, whole.composite.region.y1) << what;
            if (rank() != 0) {
              EXPECT_EQ(banded.image.width(), 0) << what;
              continue;
            }
            const auto diff = compare_images(banded.image, whole.image);
            EXPECT_TRUE(diff.bitwise()) << what << ": " << diff.rgba_mismatches << " rgba and "
                                        << diff.depth_mismatches << " depth values differ";
          }
        }
      }
  }
}

// HitArithmetic::float64 solves each hit again in the block that found it,
// on the rank holding that block, before compositing: the same pixels as
// one process holding every block.
TEST(DepthCompositing, DoubleHitsMatchSingleProcessBitwise) {
  const GlobalField field(41, 23, 19);
  Scene scene = vismo::testing::test_scene(false, 61, 29);
  scene.options.hit_arithmetic = HitArithmetic::float64;
  for (int axes : {1, 2, 3})
    for (Deal deal : {Deal::one_box_per_rank, Deal::two_blocks_per_rank, Deal::scattered})
      for (CompositeStrategy s : vismo::testing::every_strategy())
        expect_matches_single_process(field, axes, deal, scene, s);
}

TEST(OrderedOver, TranslucentMatchesSingleProcessWithinOneLevel) {
  const GlobalField field(41, 23, 19);
  const Scene scene = vismo::testing::test_scene(true, 61, 29);
  for (int axes : {1, 2, 3})
    for (Deal deal : {Deal::one_box_per_rank, Deal::two_blocks_per_rank})
      for (CompositeStrategy s : vismo::testing::every_strategy())
        expect_matches_single_process(field, axes, deal, scene, s);
}

// A volume (Gaussian extinction bump around the balls' surfaces) with a
// translucent isosurface and slice: "over" is chosen for it, and the image
// matches one process within one level at every rank count (no seams).
TEST(OrderedOver, VolumeAndMixedSceneMatchSingleProcessWithinOneLevel) {
  const GlobalField field(41, 23, 19);
  Scene scene = vismo::testing::test_scene(false, 61, 29);
  const Colormap glow({{0.0, {0.4f, 0.05f, 0.0f}}, {1.0, {1.0f, 0.9f, 0.5f}}});
  scene.volume = Volume{"", TransferFunction::gaussian(1.0, 0.12, 6.0, glow, 0.5, 1.5), false};
  for (bool mixed : {false, true}) {
    scene.isosurfaces.clear();
    scene.slices.clear();
    if (mixed) {
      scene.isosurfaces.push_back({0.6, {0.2f, 0.6f, 1.0f}, 0.5f});
      Slice slice;
      slice.plane = {{1.02, 0.5, 0.5}, {1, 0.1, 0.2}};
      slice.opacity = 0.4f;
      slice.range = ValueRange{0.0, 3.0};
      scene.slices.push_back(slice);
      scene.options.jitter = true;
    }
    for (int axes : {1, 3})
      for (CompositeStrategy s : vismo::testing::every_strategy())
        expect_matches_single_process(field, axes, Deal::one_box_per_rank, scene, s);
  }
}

// The automatic volume step comes from every rank's blocks: each rank
// marches at the step one process chooses for all of them.
TEST(OrderedOver, AutomaticVolumeStepIsOneProcessesOnEveryRank) {
  const GlobalField field(41, 23, 19);
  Scene scene = vismo::testing::test_scene(false, 61, 29);
  const Colormap glow({{0.0, {0.4f, 0.05f, 0.0f}}, {1.0, {1.0f, 0.9f, 0.5f}}});
  scene.volume = Volume{"", TransferFunction::gaussian(1.0, 0.12, 6.0, glow, 0.5, 1.5), false};
  scene.isosurfaces.clear();
  scene.options.volume_step = kAutomaticVolumeStep;
  for (int axes : {1, 3}) {
    const auto d = decompose(field, ranks(), axes, Deal::one_box_per_rank);
    const float one_process = render_blocks(vismo::testing::all_blocks(field, d), scene).stats.step;
    const DistributedRenderResult got =
        render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene, CompositeOptions{});
    EXPECT_EQ(got.stats.step, one_process) << axes << " axes, rank " << rank();
    EXPECT_NE(one_process, 1.0f);  // not the default's
    expect_matches_single_process(field, axes, Deal::one_box_per_rank, scene, CompositeStrategy::automatic);
  }
}

TEST(OddImageSizes, TinyAndOddImages) {
  // 5x3 has fewer pixels than 8 ranks have pieces; 1x1 is one pixel.
  const GlobalField field(33, 17, 17);
  for (auto [w, h] : {std::pair{1, 1}, std::pair{5, 3}, std::pair{67, 31}})
    for (bool translucent : {false, true})
      for (CompositeStrategy s : vismo::testing::every_strategy())
        expect_matches_single_process(field, 3, Deal::one_box_per_rank, vismo::testing::test_scene(translucent, w, h),
                                      s);
}

TEST(EmptyRanks, RankZeroAndOthersWithoutBlocks) {
  const GlobalField field(33, 17, 17);
  for (bool translucent : {false, true})
    for (CompositeStrategy s : vismo::testing::every_strategy())
      expect_matches_single_process(field, 2, Deal::root_without_data, vismo::testing::test_scene(translucent, 40, 20),
                                    s);
}

TEST(BlankTiles, RanksWithNoVisiblePixelsSendAlmostNothing) {
  // A close view of the left end: ranks further along x are off-screen.
  const GlobalField field(41, 17, 17);
  for (bool translucent : {false, true}) {
    Scene scene = vismo::testing::test_scene(translucent, 48, 32);
    scene.camera = Camera::perspective({0.3, 0.5, 1.3}, {0.3, 0.5, 0.5}, {0, 1, 0}, 30.0);
    for (CompositeStrategy s : vismo::testing::every_strategy()) {
      expect_matches_single_process(field, 1, Deal::one_box_per_rank, scene, s);
      // Direct send: a rank whose rectangle is empty sends no piece at all.
      const auto d = decompose(field, ranks(), 1, Deal::one_box_per_rank);
      CompositeOptions options;
      options.strategy = CompositeStrategy::direct_send;
      const auto r = render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene, options);
      if (r.composite.region.area() > 0 && rank() > 0) {
        const double x_lo = field.node(d.boxes[static_cast<std::size_t>(rank())].lo[0], 0, 0).x;
        if (x_lo > 1.0) {
          EXPECT_LE(r.composite.messages_sent, 1u) << "rank " << rank();  // its share in the final gather only
          EXPECT_EQ(r.composite.bytes_sent, r.composite.gather_bytes_sent) << "rank " << rank();
        }
      }
    }
  }
}

TEST(ImageOnEveryRank, EveryRankGetsTheSameImage) {
  const GlobalField field(33, 17, 17);
  for (bool translucent : {false, true})
    for (CompositeStrategy s : vismo::testing::every_strategy())
      expect_matches_single_process(field, 3, Deal::one_box_per_rank, vismo::testing::test_scene(translucent, 31, 15),
                                    s, true);
}

// An opaque oblique slice crossing every rank's box, alone and in front of
// part of the opaque surfaces, with its range from the data of every rank.
Scene slice_scene(bool with_surfaces) {
  Scene scene = vismo::testing::test_scene(false, 61, 29);
  if (!with_surfaces) scene.isosurfaces.clear();
  Slice slice;
  slice.plane = Plane{{1.0, 0.5, 0.55}, {0.25, -0.4, 1.0}};
  slice.colormap = Colormap::named("viridis");
  scene.slices.push_back(slice);
  return scene;
}

TEST(Slices, MatchSingleProcessAtEveryRankCount) {
  const GlobalField field(41, 23, 19);
  for (bool with_surfaces : {false, true})
    for (int axes : {1, 3})
      for (Deal deal : {Deal::one_box_per_rank, Deal::two_blocks_per_rank, Deal::root_without_data, Deal::scattered})
        expect_matches_single_process(field, axes, deal, slice_scene(with_surfaces), CompositeStrategy::automatic);
}

TEST(Slices, SlicePixelsAddUpToOneProcess) {
  const GlobalField field(41, 23, 19);
  const auto d = decompose(field, ranks(), 2, Deal::one_box_per_rank);
  const Scene scene = slice_scene(false);
  const auto got = render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene);
  const auto want = render_blocks(vismo::testing::all_blocks(field, d), scene);
  // Each slice point has exactly one owner among the ranks.
  EXPECT_EQ(got.stats.slice_pixels, want.stats.slice_pixels);
  EXPECT_GT(want.stats.slice_pixels, 0u);
}

TEST(GlobalStatistics, IdenticalOnEveryRankAndEqualToOneProcess) {
  const GlobalField field(41, 23, 19);
  const auto d = decompose(field, ranks(), 3, Deal::two_blocks_per_rank);
  const auto mine = vismo::testing::blocks_of(field, d, rank());
  const Moments m = global_field_moments(comm(), mine);
  Moments one;
  for (const AnyField& b : vismo::testing::all_blocks(field, d)) one = merge_moments(one, field_moments(b));
  char bits[2 * sizeof(double)];
  std::memcpy(bits, &m.mean, sizeof(double));
  std::memcpy(bits + sizeof(double), &m.m2, sizeof(double));
  const auto all = gather_strings(std::string(bits, sizeof bits));
  for (const std::string& s : all) EXPECT_EQ(s, all[0]) << "moments differ between ranks";
  EXPECT_EQ(m.count, one.count);
  EXPECT_EQ(m.mean, one.mean);
  EXPECT_EQ(m.m2, one.m2);

  // A level at mean + 1.5 sigma renders as one process resolving it.
  Scene scene = vismo::testing::test_scene(false, 40, 20);
  scene.isosurfaces[0].statistic = LevelStatistic{-1.2};
  for (CompositeStrategy s : vismo::testing::every_strategy())
    expect_matches_single_process(field, 3, Deal::two_blocks_per_rank, scene, s);
}

// Ranks that own disjoint nodes with ghost layers (uneven, periodic along
// x), node- or cell-centred: the composited image equals one process
// rendering every block.
TEST(DisjointOwnership, GhostLayersAndPeriodicAxisMatchSingleProcessBitwise) {
  for (const Centring centring : {Centring::node, Centring::cell}) {
    vismo::testing::BlockShape shape;
    shape.cuts = {vismo::testing::even_cuts(37, ranks()), vismo::testing::even_cuts(25, 1), vismo::testing::even_cuts(25, 1)};
    shape.ghosts = GhostWidths{{1, 1, 1}, {2, 2, 2}};
    shape.periodic = {true, false, false};
    shape.centring = centring;
    const vismo::testing::DecomposedField field({37, 25, 25}, shape);
    const std::vector<AnyField> all = field.blocks();
    const Scene scene = vismo::testing::test_scene(false, 64, 40);
    const DistributedRenderResult got =
        render_distributed(comm(), {all[static_cast<std::size_t>(rank())]}, scene, CompositeOptions{});
    if (rank() != 0) continue;
    const auto diff = compare_images(got.image, render_blocks(all, scene).image);
    EXPECT_TRUE(diff.bitwise()) << (centring == Centring::cell ? "cell" : "node") << "-centred: " << diff.rgba_mismatches
                                << " rgba and " << diff.depth_mismatches << " depth values differ";
  }
}

// Ranks whose blocks keep one ghost layer (cut along x, and along y too
// at 4 and 8 ranks; periodic along x or not): each rank fetches the layers
// its block lacks from the ranks that own those nodes
// (RenderOptions::fetch_ghost_layers), and the opaque isosurface is the
// assembled grid's bit for bit, as render_blocks of every block makes it.
TEST(DisjointOwnership, FetchedGhostLayersMatchTheAssembledGridBitwise) {
  const int along_y = ranks() >= 4 && ranks() % 2 == 0 ? 2 : 1;
  for (const bool periodic : {false, true}) {
    vismo::testing::BlockShape shape;
    shape.cuts = {vismo::testing::even_cuts(37, ranks() / along_y), vismo::testing::even_cuts(25, along_y),
                  vismo::testing::even_cuts(25, 1)};
    shape.ghosts = GhostWidths{{1, 1, 1}, {1, 1, 1}};
    shape.periodic = {periodic, false, false};
    const vismo::testing::DecomposedField field({37, 25, 25}, shape);
    const std::vector<AnyField> all = field.blocks();
    Scene scene = vismo::testing::test_scene(false, 64, 40);
    scene.options.hit_correction = HitCorrection::none;
    const DistributedRenderResult got =
        render_distributed(comm(), {all[static_cast<std::size_t>(rank())]}, scene, CompositeOptions{});
    const RenderResult one_process = render_blocks(all, scene);
    const std::string what = periodic ? "periodic along x" : "not periodic";
    if (ranks() > 1 || periodic) {  // (one block without a wrap lacks nothing)
      EXPECT_GT(got.stats.ghost_nodes_fetched, 0u) << what;
    }
    EXPECT_EQ(got.stats.ghost_nodes_fetched, one_process.stats.ghost_nodes_fetched) << what;
    if (rank() != 0) continue;
    const RenderResult assembled = render_blocks({field.reference()}, scene);
    for (const Image* want : {&one_process.image, &assembled.image}) {
      const auto diff = compare_images(got.image, *want);
      EXPECT_TRUE(diff.bitwise()) << what << (want == &assembled.image ? ", assembled grid: " : ", render_blocks: ")
                                  << diff.rgba_mismatches << " rgba and " << diff.depth_mismatches
                                  << " depth values differ";
    }
  }
}

// The rank that gets the bad input in the error tests.
int bad_rank() { return ranks() > 2 ? 2 : ranks() - 1; }

// Runs `step` (which must throw on every rank), checks every rank got the
// same vismo::Error, naming `expected_text`. A rank left waiting would hang
// the test until CTest's timeout fails it (no wall-clock bound here: the
// machines are shared and noisy).
void expect_same_error_everywhere(const std::function<void()>& step, const std::string& expected_text) {
  std::string message = "(no exception)";
  try {
    step();
  } catch (const Error& e) {
    message = e.what();
  }
  const auto all = gather_strings(message);
  for (std::size_t r = 0; r < all.size(); ++r) EXPECT_EQ(all[r], all[0]) << "rank " << r;
  EXPECT_NE(message.find(expected_text), std::string::npos) << message;
}

TEST(Errors, BadFieldViewOnOneRankReachesEveryRank) {
  expect_same_error_everywhere(
      [] {
        run_collectively(comm(), [] {
          if (rank() == bad_rank()) FieldView<float> broken(nullptr, {4, 4, 4}, {}, {1, 1, 1}, {}, "pressure");
        });
      },
      "rank " + std::to_string(bad_rank()) + " of " + std::to_string(ranks()) + ": field 'pressure' has null data");
}

TEST(Errors, NonFiniteValueOnOneRankWithStatisticLevel) {
  const GlobalField field(33, 17, 17);
  const auto d = decompose(field, ranks(), 1, Deal::one_box_per_rank);
  // The bad rank's block views its own copy of the data with a NaN in it.
  GlobalField poisoned(33, 17, 17);
  const vismo::testing::NodeBox& box = d.boxes[static_cast<std::size_t>(bad_rank())];
  poisoned.values()[poisoned.index(box.lo[0] + 1, 2, 3)] = std::numeric_limits<float>::quiet_NaN();
  std::vector<AnyField> blocks{(rank() == bad_rank() ? poisoned : field).view(box, "enstrophy")};
  if (rank() != bad_rank()) blocks = vismo::testing::blocks_of(field, d, rank());
  Scene scene = vismo::testing::test_scene(false, 32, 16);
  scene.isosurfaces[0].statistic = LevelStatistic{4.0};
  expect_same_error_everywhere([&] { render_distributed(comm(), blocks, scene); },
                               "rank " + std::to_string(bad_rank()) + " of " + std::to_string(ranks()) +
                                   ": field 'enstrophy' has a non-finite value at node (1, 2, 3)");
}

TEST(Errors, InvalidOptionOnOneRankFailsTheRenderEverywhere) {
  const GlobalField field(33, 17, 17);
  const auto d = decompose(field, ranks(), 2, Deal::one_box_per_rank);
  Scene scene = vismo::testing::test_scene(false, 32, 16);
  if (rank() == bad_rank()) scene.options.step = -1.0f;  // caught by this rank's render
  expect_same_error_everywhere(
      [&] { render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene); },
      "rank " + std::to_string(bad_rank()) + " of " + std::to_string(ranks()) + ": options.step must lie in [1/1024, 8]");
}

TEST(Errors, DifferentSceneOnOneRankIsNamed) {
  if (ranks() < 2) GTEST_SKIP() << "needs two ranks";
  const GlobalField field(33, 17, 17);
  const auto d = decompose(field, ranks(), 1, Deal::one_box_per_rank);
  Scene scene = vismo::testing::test_scene(false, 32, 16);
  if (rank() == bad_rank()) scene.width = 33;
  expect_same_error_everywhere([&] { render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene); },
                               "rank " + std::to_string(bad_rank()) + " of " + std::to_string(ranks()) +
                                   " has scene.width = 33 where rank 0 has 32");
}

TEST(Errors, FetchingGhostLayersOnSomeRanksOnlyIsNamed) {
  if (ranks() < 2) GTEST_SKIP() << "needs two ranks";
  const GlobalField field(33, 17, 17);
  const auto d = decompose(field, ranks(), 1, Deal::one_box_per_rank);
  Scene scene = vismo::testing::test_scene(false, 32, 16);
  scene.options.fetch_ghost_layers = rank() != bad_rank();
  expect_same_error_everywhere([&] { render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene); },
                               "options.fetch_ghost_layers is on for rank(s) ");
}

TEST(Errors, OverlappingBlocksOfTwoRanksAreRefusedForOpaqueScenes) {
  if (ranks() < 2) GTEST_SKIP() << "needs two ranks";
  const GlobalField field(33, 17, 17);
  // Every rank passes the whole grid: each block overlaps every other rank's.
  const std::vector<AnyField> blocks{field.view(field.all(), "rho")};
  const Scene scene = vismo::testing::test_scene(false, 32, 16);
  expect_same_error_everywhere([&] { render_distributed(comm(), blocks, scene); },
                               "a block of rank 0 [0.000000, 2.000000] x [0.000000, 1.000000] x [0.000000, 1.000000] "
                               "and a block of rank 1 ");
}

TEST(Errors, UnwritableOutputOnRankZeroReachesEveryRank) {
  const GlobalField field(33, 17, 17);
  const auto d = decompose(field, ranks(), 1, Deal::one_box_per_rank);
  Scene scene = vismo::testing::test_scene(false, 16, 8);
  scene.output = "/nonexistent-vismo-dir/out.png";
  expect_same_error_everywhere([&] { render_distributed(comm(), vismo::testing::blocks_of(field, d, rank()), scene); },
                               "rank 0 of " + std::to_string(ranks()) + ": ");
}

}  // namespace

int main(int argc, char** argv) { return vismo::testing::run_mpi_tests(argc, argv, g_comm); }
