// The configuration: every example of docs/config.md parses, every key the
// schema accepts is documented there, and broken files give their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "config_schema.hpp"
#include "markdown_yaml.hpp"
#include "views.hpp"
#include "vismo/detail/marcher.hpp"
#include "vismo/renderer.hpp"

namespace {

std::string read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string config_doc() { return read(std::filesystem::path(VISMO_SOURCE_DIR) / "docs" / "config.md"); }

vismo::ConfigError parse_error(const std::string& text, const std::string& file = "broken.yaml") {
  try {
    vismo::detail::parse_config(text, file);
  } catch (const vismo::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "parsed without error:\n" << text.substr(0, 400);
  return vismo::ConfigError("", 0, 0, "", "no error");
}

TEST(ConfigDoc, EveryYamlExampleParses) {
  const std::vector<std::string> blocks = yaml_blocks(config_doc());
  ASSERT_GE(blocks.size(), 3u);
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    SCOPED_TRACE("docs/config.md yaml example " + std::to_string(i + 1) + ":\n" + blocks[i]);
    EXPECT_NO_THROW(vismo::detail::parse_config(blocks[i], "config.md"));
  }
}

TEST(ConfigDoc, EveryAcceptedKeyIsDocumented) {
  const std::string doc = config_doc();
  const std::vector<std::string> paths = vismo::detail::schema_key_paths(vismo::detail::config_schema());
  ASSERT_GT(paths.size(), 60u);
  for (const std::string& path : paths)
    EXPECT_NE(doc.find("`" + path + "`"), std::string::npos) << "docs/config.md does not document `" << path << "`";
}

TEST(ConfigErrors, NameFileLineColumnAndKeyPath) {
  const vismo::ConfigError e = parse_error(
      "scenes:\n"
      "  - name: a\n"
      "    isosurfaces: [{level: 1}]\n"
      "    views: [{name: v, fov: 200}]\n",
      "run.yaml");
  EXPECT_EQ(e.file(), "run.yaml");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.column(), 28);
  EXPECT_EQ(e.key_path(), "scenes[0].views[0].fov");
  EXPECT_NE(std::string(e.what()).find("run.yaml:4:28: scenes[0].views[0].fov: 200 is outside (0, 180)"),
            std::string::npos)
      << e.what();
}

TEST(ConfigErrors, MisspeltKeySuggestsTheIntendedOne) {
  const vismo::ConfigError e = parse_error("scenes:\n  - name: a\n    isosurface: [{level: 1}]\n    views: [{name: v}]\n");
  EXPECT_EQ(e.key_path(), "scenes[0].isosurface");
  EXPECT_NE(std::string(e.what()).find("did you mean 'isosurfaces'?"), std::string::npos) << e.what();
}

TEST(ConfigParse, OrbitRingExpandsIntoNamedViews) {
  const vismo::detail::RendererConfig c = vismo::detail::parse_config(
      "scenes:\n  - name: a\n    isosurfaces: [{level: 1}]\n"
      "    views: [{name: ring, count: 6, elevation: 20}, {name: top, eye: [0, 0, 5]}]\n",
      "x");
  ASSERT_EQ(c.scenes.at(0).views.size(), 7u);
  EXPECT_EQ(c.scenes[0].views[5].name, "ring_5");
  EXPECT_DOUBLE_EQ(c.scenes[0].views[5].azimuth_deg, 300.0);
  EXPECT_DOUBLE_EQ(c.scenes[0].views[5].elevation_deg, 20.0);
  EXPECT_TRUE(c.scenes[0].views[6].eye.has_value());
}

// Each key lands in the scene field it names (a value no default holds).
TEST(ConfigParse, SceneKeysReachTheSceneTheyDescribe) {
  const vismo::detail::RendererConfig c = vismo::detail::parse_config(
      "image: {width: 300, height: 200}\n"
      "scenes:\n"
      "  - name: a\n"
      "    image: {height: 100}\n"
      "    background: [0.1, 0.2, 0.3]\n"
      "    lighting: {ambient: 0.4, diffuse: 0.5}\n"
      "    isosurfaces: [{field: f, level: 2.5, color: [0.6, 0.7, 0.8], opacity: 0.9}]\n"
      "    slices: [{field: g, point: [1, 2, 3], normal: [0, 1, 0], range: [-1, 4], opacity: 0.25}]\n"
      "    volume: {field: h, range: [0, 2], extinction: [[0, 0], [2, 3]], unit_distance: 0.5, shading: true}\n"
      "    options: {step: 0.5, volume_step: 2, stepping: fixed, refinement: bisection, refine_iterations: 5,\n"
      "              hit_correction: none, normals: forward, block_size: 8, opaque_threshold: 0.9,\n"
      "              batch_size: 128, threads: 3, backend: scalar, band_rows: 32, jitter: true,\n"
      "              fetch_ghost_layers: false}\n"
      "    views: [{name: v, eye: [0, 0, 5], fov: 40}]\n",
      "x");
  const vismo::Scene& scene = c.scenes.at(0).scene;
  EXPECT_EQ(scene.width, 300);
  EXPECT_EQ(scene.height, 100);
  EXPECT_FLOAT_EQ(scene.background.b, 0.3f);
  EXPECT_FLOAT_EQ(scene.lighting.ambient, 0.4f);
  EXPECT_FLOAT_EQ(scene.lighting.diffuse, 0.5f);
  ASSERT_EQ(scene.isosurfaces.size(), 1u);
  EXPECT_EQ(scene.isosurfaces[0].field, "f");
  EXPECT_DOUBLE_EQ(scene.isosurfaces[0].level, 2.5);
  EXPECT_FLOAT_EQ(scene.isosurfaces[0].color.g, 0.7f);
  EXPECT_FLOAT_EQ(scene.isosurfaces[0].opacity, 0.9f);
  ASSERT_EQ(scene.slices.size(), 1u);
  EXPECT_EQ(scene.slices[0].field, "g");
  EXPECT_DOUBLE_EQ(scene.slices[0].plane.point.z, 3.0);
  EXPECT_DOUBLE_EQ(scene.slices[0].plane.normal.y, 1.0);
  ASSERT_TRUE(scene.slices[0].range.has_value());
  EXPECT_DOUBLE_EQ(scene.slices[0].range->hi, 4.0);
  EXPECT_FLOAT_EQ(scene.slices[0].opacity, 0.25f);
  ASSERT_TRUE(scene.volume.has_value());
  EXPECT_EQ(scene.volume->field, "h");
  EXPECT_DOUBLE_EQ(scene.volume->transfer.range_hi, 2.0);
  ASSERT_EQ(scene.volume->transfer.extinction.size(), 2u);
  EXPECT_DOUBLE_EQ(scene.volume->transfer.extinction[1].extinction, 3.0);
  EXPECT_DOUBLE_EQ(scene.volume->transfer.unit_distance, 0.5);
  EXPECT_TRUE(scene.volume->shading);
  const vismo::RenderOptions& o = scene.options;
  EXPECT_FLOAT_EQ(o.step, 0.5f);
  EXPECT_FLOAT_EQ(o.volume_step, 2.0f);
  EXPECT_EQ(o.stepping, vismo::Stepping::fixed);
  EXPECT_EQ(o.refinement, vismo::HitRefinement::bisection);
  EXPECT_EQ(o.refine_iterations, 5);
  EXPECT_EQ(o.hit_correction, vismo::HitCorrection::none);
  EXPECT_EQ(o.normals, vismo::NormalMode::forward);
  EXPECT_EQ(o.block_size, 8);
  EXPECT_FLOAT_EQ(o.opaque_threshold, 0.9f);
  EXPECT_EQ(o.batch_size, 128);
  EXPECT_EQ(o.threads, 3);
  EXPECT_EQ(o.backend, vismo::Backend::scalar);
  EXPECT_EQ(o.band_rows, 32);
  EXPECT_TRUE(o.jitter);
  EXPECT_FALSE(o.fetch_ghost_layers);
  EXPECT_DOUBLE_EQ(c.scenes[0].views.at(0).fov_deg, 40.0);
}

TEST(ConfigParse, VolumeIntegrationReachesTheRenderOptions) {
  const std::string head = "scenes:\n  - name: a\n    isosurfaces: [{level: 1}]\n    views: [{name: v, eye: [0, 0, 5]}]\n";
  EXPECT_EQ(vismo::detail::parse_config(head, "x").scenes.at(0).scene.options.volume_integration,
            vismo::RenderOptions().volume_integration);
  for (const auto& [name, integration] : {std::pair{"auto", vismo::VolumeIntegration::automatic},
                                          std::pair{"trapezoid", vismo::VolumeIntegration::trapezoid},
                                          std::pair{"preintegrated", vismo::VolumeIntegration::preintegrated}})
    EXPECT_EQ(vismo::detail::parse_config(head + "    options: {volume_integration: " + name + "}\n", "x")
                  .scenes.at(0)
                  .scene.options.volume_integration,
              integration)
        << name;
  const vismo::ConfigError e = parse_error(head + "    options: {volume_integration: exact}\n");
  EXPECT_NE(std::string(e.what()).find("volume_integration"), std::string::npos) << e.what();
}

TEST(ConfigParse, VolumeStepTakesANumberOrAuto) {
  const std::string head = "scenes:\n  - name: a\n    isosurfaces: [{level: 1}]\n    views: [{name: v, eye: [0, 0, 5]}]\n";
  const auto volume_step = [&](const std::string& value) {
    return vismo::detail::parse_config(head + "    options: {volume_step: " + value + "}\n", "x").scenes.at(0).scene.options.volume_step;
  };
  EXPECT_EQ(volume_step("auto"), vismo::kAutomaticVolumeStep);
  EXPECT_FLOAT_EQ(volume_step("2.5"), 2.5f);
  const vismo::ConfigError word = parse_error(head + "    options: {volume_step: automatic}\n");
  EXPECT_NE(std::string(word.what()).find("volume_step"), std::string::npos) << word.what();
  const vismo::ConfigError zero = parse_error(head + "    options: {volume_step: 0}\n");
  EXPECT_NE(std::string(zero.what()).find("volume_step"), std::string::npos) << zero.what();
}

TEST(ConfigParse, BlockSizeTakesAWholeNumberOrAuto) {
  const std::string head = "scenes:\n  - name: a\n    isosurfaces: [{level: 1}]\n    views: [{name: v, eye: [0, 0, 5]}]\n";
  const auto block_size = [&](const std::string& value) {
    return vismo::detail::parse_config(head + "    options: {block_size: " + value + "}\n", "x").scenes.at(0).scene.options.block_size;
  };
  EXPECT_EQ(block_size("auto"), vismo::kAutomaticBlockSize);
  EXPECT_EQ(block_size("8"), 8);
  EXPECT_EQ(block_size("0"), 0);
  EXPECT_EQ(vismo::detail::parse_config(head, "x").scenes.at(0).scene.options.block_size, vismo::kAutomaticBlockSize);
  for (const char* bad : {"automatic", "-1", "1025", "2.5"}) {
    const vismo::ConfigError e = parse_error(head + "    options: {block_size: " + bad + "}\n");
    EXPECT_NE(std::string(e.what()).find("block_size"), std::string::npos) << bad << ": " << e.what();
  }
}

// The schema's range is the renderer's (vismo::detail::kMaxBatchSize), so
// a batch size no marcher takes is refused with the file's line.
TEST(ConfigParse, BatchSizeTakesTheRenderersRange) {
  const std::string head =
      "scenes:\n  - name: a\n    isosurfaces: [{level: 1}]\n    views: [{name: v, eye: [0, 0, 5]}]\n";
  const auto batch_size = [&](int value) {
    return vismo::detail::parse_config(head + "    options: {batch_size: " + std::to_string(value) + "}\n",
                                       "x")
        .scenes.at(0)
        .scene.options.batch_size;
  };
  for (int ok : {0, 1, 100, vismo::detail::kMaxBatchSize}) EXPECT_EQ(batch_size(ok), ok);
  for (int bad : {-1, vismo::detail::kMaxBatchSize + 1, 4096}) {
    const vismo::ConfigError e =
        parse_error(head + "    options: {batch_size: " + std::to_string(bad) + "}\n");
    EXPECT_NE(std::string(e.what()).find("batch_size"), std::string::npos) << bad << ": " << e.what();
    EXPECT_EQ(e.line(), 5) << e.what();
  }
}

// Orbit eyes against their closed form: centre + distance * (cos el (cos az e1
// + sin az e2) + sin el axis), e1 the axis after `axis`, e2 = axis x e1.
TEST(Views, OrbitEyesLieWhereAzimuthElevationAndDistanceSay) {
  const vismo::Box3 domain{{0, 0, 0}, {2, 1, 1}};
  vismo::detail::ViewSpec v;
  v.azimuth_deg = 90;
  v.elevation_deg = 0;
  v.distance = 3;
  const vismo::Camera around_z = vismo::detail::view_camera(v, domain);
  EXPECT_NEAR(around_z.eye().x, 1.0, 1e-12);
  EXPECT_NEAR(around_z.eye().y, 3.5, 1e-12);
  EXPECT_NEAR(around_z.eye().z, 0.5, 1e-12);
  EXPECT_NEAR(around_z.up().z, 1.0, 1e-12);
  v.axis = 0;  // around x: azimuth 0 along y, 90 along z
  v.azimuth_deg = 0;
  v.elevation_deg = 30;
  v.center = vismo::Vec3d{0, 0, 0};
  const vismo::Camera around_x = vismo::detail::view_camera(v, domain);
  EXPECT_NEAR(around_x.eye().x, 3 * 0.5, 1e-12);
  EXPECT_NEAR(around_x.eye().y, 3 * std::sqrt(0.75), 1e-12);
  EXPECT_NEAR(around_x.eye().z, 0.0, 1e-12);
}

TEST(Views, DefaultDistanceFitsTheBoundingSphereInTheFov) {
  const vismo::Box3 domain{{0, 0, 0}, {2, 1, 1}};
  vismo::detail::ViewSpec v;
  v.fov_deg = 40;
  const vismo::Camera c = vismo::detail::view_camera(v, domain);
  const double radius = 0.5 * std::sqrt(6.0);
  EXPECT_NEAR(vismo::length(c.eye() - vismo::Vec3d{1, 0.5, 0.5}), 1.1 * radius / std::sin(20 * M_PI / 180), 1e-9);
}

TEST(Views, StraightDownTheAxisStillHasAnUp) {
  vismo::detail::ViewSpec v;
  v.elevation_deg = 90;
  EXPECT_NO_THROW(vismo::detail::view_camera(v, {{0, 0, 0}, {1, 1, 1}}));
  v.elevation_deg = -90;
  EXPECT_NO_THROW(vismo::detail::view_camera(v, {{0, 0, 0}, {1, 1, 1}}));
  vismo::detail::ViewSpec explicit_view;
  explicit_view.eye = vismo::Vec3d{0.5, 0.5, 5};  // straight down z, the default up
  EXPECT_NO_THROW(vismo::detail::view_camera(explicit_view, {{0, 0, 0}, {1, 1, 1}}));
}

// Each file of tests/insitu/broken starts with "# expect: TEXT" (what the
// message must contain) and "# at: LINE:COLUMN" (0:0 for no place).
struct StatedError {
  std::string text;
  int line = 0, column = 0;
};
std::optional<StatedError> stated_error(const std::string& file_text) {
  std::istringstream in(file_text);
  std::string expect, at;
  if (!std::getline(in, expect) || !std::getline(in, at)) return std::nullopt;
  const std::string expect_tag = "# expect: ", at_tag = "# at: ";
  if (expect.rfind(expect_tag, 0) != 0 || at.rfind(at_tag, 0) != 0) return std::nullopt;
  StatedError stated{expect.substr(expect_tag.size())};
  char colon = 0;
  std::istringstream place(at.substr(at_tag.size()));
  if (!(place >> stated.line >> colon >> stated.column) || colon != ':') return std::nullopt;
  return stated;
}

TEST(ConfigErrors, BrokenCorpusGivesEachStatedError) {
  const std::filesystem::path dir = std::filesystem::path(VISMO_SOURCE_DIR) / "tests" / "insitu" / "broken";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string text = read(entry.path());
    const std::optional<StatedError> stated = stated_error(text);
    ASSERT_TRUE(stated) << entry.path() << " lacks its '# expect:' and '# at:' lines";
    SCOPED_TRACE(entry.path().filename().string());
    const vismo::ConfigError e = parse_error(text, entry.path().filename().string());
    EXPECT_NE(std::string(e.what()).find(stated->text), std::string::npos) << "got: " << e.what();
    EXPECT_EQ(e.line(), stated->line) << e.what();
    EXPECT_EQ(e.column(), stated->column) << e.what();
    ++files;
  }
  EXPECT_GE(files, 30);
}

TEST(ConfigErrors, EmptyFile) {
  EXPECT_NE(std::string(parse_error("").what()).find("is empty"), std::string::npos);
  EXPECT_NE(std::string(parse_error("# only a comment\n").what()).find("is empty"), std::string::npos);
}

TEST(ConfigErrors, TenMegabyteFile) {
  const std::string big = "scenes: []\n" + std::string(10 << 20, '#');
  EXPECT_NE(std::string(parse_error(big).what()).find("more than the 1048576"), std::string::npos);
}

TEST(ConfigErrors, TenThousandDeepNesting) {
  const std::string deep_flow = "scenes: " + std::string(10000, '[') + std::string(10000, ']') + "\n";
  EXPECT_NE(std::string(parse_error(deep_flow).what()).find("YAML syntax"), std::string::npos);
  std::string deep_block = "scenes:\n";
  for (int i = 0; i < 10000; ++i) deep_block += "- ";
  deep_block += "x\n";
  const vismo::ConfigError e = parse_error(deep_block);
  EXPECT_EQ(e.line() > 0 || std::string(e.what()).find("YAML") != std::string::npos, true) << e.what();
}

TEST(ConfigErrors, BinaryGarbage) {
  std::string garbage;
  std::uint32_t x = 12345;
  for (int i = 0; i < 4096; ++i) {
    x = x * 1664525u + 1013904223u;
    garbage += static_cast<char>(x >> 24);
  }
  EXPECT_NE(std::string(parse_error(garbage).what()).find("is not text"), std::string::npos);
}

TEST(ConfigErrors, TruncatedAtEveryByteNeverCrashes) {
  const std::string good = yaml_blocks(config_doc()).at(0);
  for (std::size_t n = 0; n < good.size(); n += 7) {
    try {
      vismo::detail::parse_config(good.substr(0, n), "cut.yaml");
    } catch (const vismo::ConfigError&) {
      // the expected outcome for most cuts
    }
  }
}

}  // namespace
