// Bad input to the public calls never crashes or renders garbage: it throws a vismo::Error whose
// message names the key, field or path at fault.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "vismo/detail/marcher.hpp"
#include "vismo/composite.hpp"
#include "vismo/vismo.hpp"

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs `fn`, which must throw exactly an E (a vismo::Error) whose message contains `what`.
template <class E, class Fn>
void expect_error(Fn&& fn, const std::string& what) {
  static_assert(std::is_base_of_v<vismo::Error, E>);
  try {
    fn();
    ADD_FAILURE() << "no exception; expected one mentioning '" << what << "'";
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos)
        << "message does not mention '" << what << "': " << e.what();
  } catch (const vismo::Error& e) {
    ADD_FAILURE() << "a vismo::Error of the wrong kind: " << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a vismo::Error: " << e.what();
  }
}

// A tiny valid block (a sphere of radius 0.3 in the unit cube) and scene; each test breaks one thing.
class RenderErrors : public ::testing::Test {
 protected:
  static constexpr int kN = 9;
  std::vector<float> values_ = [] {
    std::vector<float> v(kN * kN * kN);
    for (int k = 0; k < kN; ++k)
      for (int j = 0; j < kN; ++j)
        for (int i = 0; i < kN; ++i) {
          const double x = i / 8.0 - 0.5, y = j / 8.0 - 0.5, z = k / 8.0 - 0.5;
          v[static_cast<std::size_t>(i + kN * (j + kN * k))] =
              static_cast<float>(std::sqrt(x * x + y * y + z * z));
        }
    return v;
  }();
  vismo::FieldView<float> field_{values_.data(),        {kN, kN, kN}, {0, 0, 0},
                                 {0.125, 0.125, 0.125}, {},           "sphere"};
  vismo::Scene scene_ = [] {
    vismo::Scene s;
    s.isosurfaces.push_back({0.3});
    s.width = 16;
    s.height = 8;
    s.camera = vismo::Camera::perspective({0.5, 0.5, 3}, {0.5, 0.5, 0.5}, {0, 1, 0}, 30);
    s.options.threads = 1;
    return s;
  }();

  vismo::RenderResult render() const { return vismo::render_blocks({vismo::AnyField{field_}}, scene_); }
};

TEST_F(RenderErrors, ValidSceneRendersTheSphere) {
  // The baseline every other test breaks must itself work and show the sphere in the middle.
  const vismo::RenderResult r = render();
  EXPECT_TRUE(std::isfinite(r.image.depth()[r.image.index(8, 4)]));
  EXPECT_FALSE(std::isfinite(r.image.depth()[r.image.index(0, 0)]));
}

TEST(ImageErrors, ZeroOrNegativeSizeThrows) {
  expect_error<vismo::InvalidArgument>([] { vismo::Image(0, 4); }, "0x4");
  expect_error<vismo::InvalidArgument>([] { vismo::Image(4, 0); }, "4x0");
  expect_error<vismo::InvalidArgument>([] { vismo::Image(-3, 5); }, "-3x5");
  expect_error<vismo::InvalidArgument>([] { vismo::Image(0, 0); }, "size must be positive");
}

TEST(ImageErrors, MoreThanTwoToThe31PixelsThrowsBeforeAllocating) {
  expect_error<vismo::InvalidArgument>([] { vismo::Image(65536, 65536); }, "2^31");
}

TEST_F(RenderErrors, ImageSizeZeroOrNegativeThrowsNamingTheKey) {
  for (const auto& [w, h] : {std::pair{0, 8}, std::pair{16, 0}, std::pair{-1, 8}, std::pair{16, -5}}) {
    scene_.width = w;
    scene_.height = h;
    expect_error<vismo::InvalidArgument>([&] { render(); }, "scene.width/height");
  }
}

TEST_F(RenderErrors, ImageTooLargeThrows) {
  scene_.width = 100000;
  scene_.height = 100000;
  expect_error<vismo::InvalidArgument>([&] { render(); }, "2^31");
}

TEST_F(RenderErrors, StepOutsideItsRangeThrowsNamingTheSmallestStepThatWorks) {
  // 1e-30 and denormal steps never finished (float ray positions stop advancing): refused.
  for (const float step : {0.0f, -1.0f, 8.001f, kNaNf, std::numeric_limits<float>::infinity(), 1e-30f, 1e-40f,
                           0.999f / 1024.0f}) {
    SCOPED_TRACE("step " + std::to_string(step));
    scene_.options.step = step;
    expect_error<vismo::InvalidArgument>([&] { render(); }, "options.step");
    expect_error<vismo::InvalidArgument>([&] { render(); }, "1/1024");
  }
  for (const float step : {8.0f, 0.01f}) {
    scene_.options.step = step;
    EXPECT_NO_THROW(render()) << "step " << step;
  }
}

TEST_F(RenderErrors, RefineIterationsOutOfRangeThrows) {
  for (const int refine : {-1, 17, 1000}) {
    scene_.options.refine_iterations = refine;
    expect_error<vismo::InvalidArgument>([&] { render(); }, "options.refine_iterations");
  }
  for (const int refine : {0, 16}) {
    scene_.options.refine_iterations = refine;
    EXPECT_NO_THROW(render()) << "refine " << refine;
  }
}

TEST_F(RenderErrors, BatchSizeOutOfRangeThrows) {
  for (const int batch : {-1, vismo::detail::kMaxBatchSize + 1, 4096, 5000}) {
    SCOPED_TRACE("batch " + std::to_string(batch));
    scene_.options.batch_size = batch;
    expect_error<vismo::InvalidArgument>([&] { render(); }, "options.batch_size");
  }
  // Both storages, their ends and sizes between them.
  for (const int batch : {1, 2, 17, 100, 255, 256, 257, 700, vismo::detail::kMaxBatchSize}) {
    scene_.options.batch_size = batch;
    EXPECT_NO_THROW(render()) << "batch " << batch;
  }
}

TEST_F(RenderErrors, MoreThanEightIsosurfacesThrows) {
  scene_.isosurfaces.assign(vismo::detail::kMaxIsosurfaces, vismo::Isosurface{0.3});
  EXPECT_NO_THROW(render());
  scene_.isosurfaces.push_back({0.4});
  expect_error<vismo::InvalidArgument>([&] { render(); }, "scene.isosurfaces");
}

TEST_F(RenderErrors, NonFiniteIsosurfaceLevelThrowsNamingItsIndex) {
  for (const double level : {kNaN, kInf, -kInf}) {
    scene_.isosurfaces = {vismo::Isosurface{0.3}, vismo::Isosurface{level}};
    expect_error<vismo::InvalidArgument>([&] { render(); }, "scene.isosurfaces[1].level");
  }
}

// Placed blocks of isosurfaces take one near-miss margin per frame, which
// the distributed renderer agrees over the ranks before any rank validates
// its frame: a level beyond float is refused there too, on every rank, and
// never converted (an overflow would trap).
TEST_F(RenderErrors, LevelBeyondFloatOfPlacedBlocksThrowsBeforeTheMarginIsAgreed) {
  vismo::FieldLayout layout;
  layout.placement = vismo::GridPlacement{{0, 0, 0}, {kN, kN, kN}, {false, false, false}, vismo::Ownership::disjoint};
  const vismo::FieldView<float> placed(values_.data(), {kN, kN, kN}, {0, 0, 0}, {0.125, 0.125, 0.125}, layout,
                                       "sphere");
  scene_.isosurfaces = {vismo::Isosurface{0.3}, vismo::Isosurface{1e39}};
  vismo::SerialCommunicator one;
  // (Errors agreed over the ranks come as a CollectiveError naming the rank.)
  expect_error<vismo::CollectiveError>(
      [&] { vismo::render_distributed(one, std::vector<vismo::AnyField>{placed}, scene_, vismo::CompositeOptions{}); },
      "rank 0 of 1: scene.isosurfaces[1].level");
  expect_error<vismo::InvalidArgument>([&] { vismo::render_blocks({vismo::AnyField{placed}}, scene_); },
                                       "scene.isosurfaces[1].level");
}

// A float block whose missing ghost layer a double block of the same
// field owns (RenderOptions::fetch_ghost_layers) takes the neighbour's
// values converted to float: a value beyond float, or a NaN, reaches the
// copy as a NaN, never through a conversion that would trap, and the frame
// throws naming the field.
TEST_F(RenderErrors, FetchedGhostNodeBeyondFloatThrowsInsteadOfTrapping) {
  constexpr std::int64_t kOwned = 8, kSide = 8;
  std::vector<float> low((kOwned + 2) * (kSide + 2) * (kSide + 2), 0.0f);
  std::vector<double> high(low.size(), 0.0);
  const auto layout_of = [&](std::int64_t offset) {
    vismo::FieldLayout layout;
    layout.ghost = 1;
    layout.placement = vismo::GridPlacement{{offset, 0, 0}, {2 * kOwned, kSide, kSide}, {false, false, false},
                                            vismo::Ownership::disjoint};
    return layout;
  };
  for (const double bad : {1e300, kNaN}) {
    // The high block's second owned node along x: the low block's second
    // high ghost layer, which it lacks and fetches.
    std::fill(high.begin(), high.end(), 0.5);
    high[static_cast<std::size_t>(((1 + 3) * (kSide + 2) + 1 + 3) * (kOwned + 2) + 1 + 1)] = bad;
    const std::vector<vismo::AnyField> blocks{
        vismo::FieldView<float>(low.data(), {kOwned, kSide, kSide}, {0, 0, 0}, {0.125, 0.125, 0.125}, layout_of(0),
                                "f"),
        vismo::FieldView<double>(high.data(), {kOwned, kSide, kSide}, {1.0, 0, 0}, {0.125, 0.125, 0.125},
                                 layout_of(kOwned), "f")};
    scene_.isosurfaces = {vismo::Isosurface{0.3}};
    scene_.camera.reset();
    expect_error<vismo::InvalidArgument>([&] { vismo::render_blocks(blocks, scene_); }, "field 'f'");
  }
}

TEST_F(RenderErrors, OpacityOrColourOutOfRangeThrows) {
  for (const float opacity : {-0.1f, 1.5f, kNaNf}) {
    scene_.isosurfaces = {vismo::Isosurface{0.3, {1, 1, 1}, opacity}};
    expect_error<vismo::InvalidArgument>([&] { render(); }, "scene.isosurfaces[0].opacity");
  }
  for (const vismo::Color colour : {vismo::Color{-1, 0, 0}, vismo::Color{0, kNaNf, 0}}) {
    scene_.isosurfaces = {vismo::Isosurface{0.3, colour, 1}};
    expect_error<vismo::InvalidArgument>([&] { render(); }, "scene.isosurfaces[0].color");
  }
}

TEST_F(RenderErrors, OpaqueThresholdThreadsAndLightingOutOfRangeThrow) {
  for (const float threshold : {0.0f, 1.01f, kNaNf}) {
    scene_.options.opaque_threshold = threshold;
    expect_error<vismo::InvalidArgument>([&] { render(); }, "options.opaque_threshold");
  }
  scene_.options.opaque_threshold = 1.0f;
  scene_.options.threads = -1;
  expect_error<vismo::InvalidArgument>([&] { render(); }, "options.threads");
  scene_.options.threads = 1;
  scene_.lighting.diffuse = kNaNf;
  expect_error<vismo::InvalidArgument>([&] { render(); }, "scene.lighting");
}

TEST_F(RenderErrors, NoBlocksThrows) {
  expect_error<vismo::InvalidArgument>([&] { vismo::render_blocks(std::vector<vismo::AnyField>{}, scene_); }, "no blocks");
  expect_error<vismo::InvalidArgument>([&] { vismo::render_local(std::vector<vismo::AnyField>{}, scene_); }, "no blocks");
}

TEST_F(RenderErrors, DefaultConstructedFieldViewThrowsInsteadOfReadingNull) {
  // A view that was never given data (e.g. a resized vector of blocks) must not be sampled.
  for (const vismo::AnyField& empty :
       {vismo::AnyField{vismo::FieldView<float>{}}, vismo::AnyField{vismo::FieldView<double>{}}}) {
    expect_error<vismo::InvalidArgument>(
        [&] {
          vismo::render_blocks({vismo::AnyField{field_}, empty}, scene_);
        },
        "'field'");
  }
  expect_error<vismo::InvalidArgument>([] { vismo::render(vismo::FieldView<float>{}); },
                                       "'field' has no data");
}

TEST_F(RenderErrors, UnwritableOutputPathThrowsIoErrorNamingThePath) {
  // Tests run as root in CI, so permissions cannot make a path unwritable: use a missing directory and a
  // path below a regular file instead.
  const std::filesystem::path missing_dir =
      std::filesystem::temp_directory_path() / "vismo-no-such-dir-7f3a" / "x.png";
  std::filesystem::remove_all(missing_dir.parent_path());
  scene_.output = missing_dir.string();
  expect_error<vismo::IoError>([&] { render(); }, missing_dir.string());

  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("vismo-errors-" + std::to_string(::getpid()) + ".txt");
  std::ofstream(file) << "not a directory";
  scene_.output = (file / "x.png").string();
  expect_error<vismo::IoError>([&] { render(); }, (file / "x.png").string());
  std::filesystem::remove(file);
}

TEST_F(RenderErrors, UnknownOutputExtensionThrowsIoError) {
  scene_.output = (std::filesystem::temp_directory_path() / "vismo-errors.not-an-image-format").string();
  expect_error<vismo::IoError>([&] { render(); }, scene_.output);
}

TEST(BackendErrors, UnknownBackendNameThrowsNamingIt) {
  for (const std::string name : {"cuda", "", "Scalar", "scalar "}) {
    expect_error<vismo::InvalidArgument>([&] { vismo::parse_backend(name); }, "'" + name + "'");
  }
  for (const vismo::Backend b :
       {vismo::Backend::automatic, vismo::Backend::scalar, vismo::Backend::highway, vismo::Backend::ve})
    EXPECT_EQ(vismo::parse_backend(vismo::backend_name(b)), b);
}

TEST_F(RenderErrors, BackendNotCompiledInThrowsNamingIt) {
  const std::vector<vismo::Backend> available = vismo::available_backends();
  ASSERT_FALSE(available.empty());
  EXPECT_NE(std::find(available.begin(), available.end(), vismo::Backend::scalar), available.end())
      << "the scalar reference backend is always compiled";
  int missing = 0;
  for (const vismo::Backend b : {vismo::Backend::highway, vismo::Backend::ve}) {
    if (std::find(available.begin(), available.end(), b) != available.end()) continue;
    ++missing;
    scene_.options.backend = b;
    expect_error<vismo::InvalidArgument>([&] { render(); }, std::string("'") + vismo::backend_name(b) + "'");
  }
  if (missing == 0) GTEST_SKIP() << "every backend is compiled into this build";
}

TEST(FieldErrors, ErrorsFromFieldsAreVismoErrors) {
  // What a simulation catches: one base class for everything vismo throws.
  try {
    vismo::FieldView<float>(nullptr, {4, 4, 4});
    ADD_FAILURE() << "no exception";
  } catch (const vismo::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'field'"), std::string::npos);
  }
}

}  // namespace
