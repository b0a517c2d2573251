// vismo::Renderer on one process: publishing every due scene and view,
// triggers, asynchronous output, write errors, reloads and thread rules.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <poll.h>
#include <sys/stat.h>
#include <unistd.h>

#include "error_message.hpp"
#include "spheres.hpp"
#include "vismo/composite.hpp"
#include "vismo/statistics.hpp"
#include "vismo/render.hpp"
#include "vismo/renderer.hpp"

namespace {

namespace fs = std::filesystem;
using vismo_test::expect_error_naming;

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A fresh folder per test under the build tree's temporary directory.
fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vismo_renderer_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

using AnyFieldsByName = std::pair<std::string, std::vector<vismo::AnyField>>;

// Two 16^3 subdomains of the spheres dataset: small enough for every build.
struct SmallSpheres {
  vismo::spheres::Dataset data{vismo::spheres::with_size(16, 1, 1.0)};
};

std::string config(const fs::path& dir, const std::string& scenes, const std::string& output_extra = "") {
  return "image: {width: 48, height: 24}\n"
         "output: {directory: \"" + dir.string() + "\", name: \"{scene}_{view}_{step:4}\"" + output_extra + "}\n"
         "scenes:\n" + scenes;
}

const std::string kTwoScenes =
    "  - name: surface\n"
    "    isosurfaces: [{field: distance, level: 1}]\n"
    "    views: [{name: ring, count: 3, elevation: 20}]\n"
    "  - name: cut\n"
    "    trigger: {every_steps: 2}\n"
    "    slices: [{field: distance, point: [1, 0.5, 0.5], normal: [0, 0, 1]}]\n"
    "    views: [{name: top, eye: [1, 0.5, 4]}]\n";

TEST(Renderer, PublishesEveryViewOfEveryDueSceneAndCloseWritesThemAll) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("publish");
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, kTwoScenes)));
  r.add_field("distance", s.data.blocks);
  const vismo::PublishReport step1 = r.publish(1, 0.1);
  ASSERT_EQ(step1.images.size(), 3u);  // "cut" fires on even steps only
  EXPECT_EQ(step1.images[2].view, "ring_2");
  EXPECT_EQ(step1.images[2].path, (dir / "surface_ring_2_0001.png").string());
  EXPECT_EQ(step1.images[0].stats.pixels, 48u * 24u);
  const vismo::PublishReport step2 = r.publish(2, 0.2);
  ASSERT_EQ(step2.images.size(), 4u);
  r.close();
  for (const auto& report : {step1, step2})
    for (const vismo::PublishedImage& image : report.images)
      EXPECT_GT(fs::file_size(image.path), 0u) << image.path;
  EXPECT_GT(step2.blocking_seconds, 0.0);
  EXPECT_EQ(step2.field_bytes, 2u * 16 * 16 * 16 * sizeof(float));
  EXPECT_GE(step2.held_bytes, step2.queued_bytes);
}

// A FIFO in place of an image file: its writer blocks in open() until
// drain() (or the destructor) reads it, holding the images queued behind it.
class BlockingImageFile {
 public:
  explicit BlockingImageFile(fs::path path) : path_(std::move(path)) {
    if (::mkfifo(path_.c_str(), 0600) != 0) ADD_FAILURE() << "mkfifo " << path_;
  }
  ~BlockingImageFile() { drain(); }
  BlockingImageFile(const BlockingImageFile&) = delete;
  BlockingImageFile& operator=(const BlockingImageFile&) = delete;
  // Reads the image to its end, which lets its writer go on.
  std::size_t drain() {
    if (drained_) return 0;
    drained_ = true;
    const int fd = ::open(path_.c_str(), O_RDONLY);
    std::size_t bytes = 0;
    char buffer[1 << 16];
    for (ssize_t n; fd >= 0 && (n = ::read(fd, buffer, sizeof buffer)) > 0;) bytes += static_cast<std::size_t>(n);
    if (fd >= 0) ::close(fd);
    return bytes;
  }

 private:
  fs::path path_;
  bool drained_ = false;
};

// Memory: queued images hold their 8-bit pixels (3 bytes a pixel for PNG
// without alpha, not the float image's 20), and what vismo keeps besides is
// at most the one float image its views reuse (and the survey's tables,
// bounded by the field). The first image's file is a FIFO that no one reads
// yet, so all three images of the step are queued when publish returns.
TEST(Renderer, QueuedImagesHoldEightBitPixelsAndViewsReuseOneFloatImage) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("memory");
  constexpr std::uint64_t kWidth = 1024, kHeight = 512, kViews = 3;
  const std::string text = "image: {width: 1024, height: 512}\n"
                           "output: {directory: \"" + dir.string() + "\", name: \"{view}\", queue_depth: 8}\n"
                           "scenes:\n  - name: s\n    isosurfaces: [{level: 1}]\n"
                           "    views: [{name: ring, count: 3, elevation: 20}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(text));
  BlockingImageFile first(dir / "ring_0.png");  // destroyed before the renderer, which waits for it
  r.add_field("distance", s.data.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  ASSERT_EQ(report.images.size(), kViews);
  ASSERT_EQ(report.queued_images, kViews);
  const std::uint64_t pixels = kWidth * kHeight;
  EXPECT_EQ(report.queued_bytes, kViews * 3 * pixels);
  const std::uint64_t float_image = pixels * (4 + 1) * sizeof(float);
  EXPECT_GE(report.held_bytes, report.queued_bytes);
  EXPECT_LE(report.held_bytes, report.queued_bytes + float_image + report.field_bytes);
  EXPECT_GT(first.drain(), 0u);
  r.close();
  EXPECT_EQ(read(dir / "ring_1.png").substr(1, 3), "PNG");
}

TEST(Renderer, DueFollowsEveryTriggerKind) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("due");
  const std::string scenes =
      "  - name: by_steps\n    trigger: {every_steps: 5}\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n"
      "  - name: by_time\n    trigger: {every_time: 0.5}\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n"
      "  - name: listed\n    trigger: {at_steps: [7]}\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scenes)));
  r.add_field("distance", s.data.blocks);
  EXPECT_TRUE(r.due(0, 0.0));   // first time slot
  EXPECT_EQ(r.publish(0, 0.0).images.size(), 2u);  // by_steps and by_time
  EXPECT_FALSE(r.due(1, 0.3));  // same half-unit slot, not a multiple of 5, not listed
  EXPECT_TRUE(r.due(5, 0.4));
  EXPECT_TRUE(r.due(7, 0.45));
  EXPECT_TRUE(r.due(3, 0.6));   // a new slot
  EXPECT_EQ(r.publish(3, 0.6).images.size(), 1u);
  EXPECT_FALSE(r.due(4, 0.9));
  r.close();
}

TEST(Renderer, ConditionOnAFieldStatisticDecides) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("condition");
  // The distance field's maximum is about sqrt(3) * 0.5 / 0.4 = 2.17.
  const std::string scenes =
      "  - name: high\n    trigger: {condition: {field: distance, statistic: max, above: 2}}\n"
      "    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n"
      "  - name: low\n    trigger: {condition: {field: distance, statistic: min, below: 0}}\n"
      "    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scenes)));
  r.add_field("distance", s.data.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  ASSERT_EQ(report.images.size(), 1u);
  EXPECT_EQ(report.images[0].scene, "high");
}

// sigmas: k draws the level mean + k standard deviations of the field (the
// image of that level given as a number), and a condition on the mean
// holds on the side of its bound where the mean lies.
TEST(Renderer, SigmaLevelsAndMeanConditionsUseTheFieldsMoments) {
  SmallSpheres s;
  vismo::SerialCommunicator one;
  const vismo::Moments m = vismo::global_field_moments(one, s.data.blocks);
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", v);
    return std::string(text);
  };
  const fs::path dir = fresh_folder("sigmas");
  const std::string view = "    views: [{name: v, eye: [1, 0.5, 4]}]\n";
  const std::string scenes =
      "  - name: sigmas\n    isosurfaces: [{sigmas: 0.5}]\n" + view +
      "  - name: level\n    isosurfaces: [{level: " + number(m.mean + 0.5 * m.standard_deviation()) + "}]\n" + view +
      "  - name: lower\n    isosurfaces: [{sigmas: -0.5}]\n" + view +
      "  - name: mean_above\n    trigger: {condition: {field: distance, statistic: mean, above: " +
      number(m.mean - 0.01) + "}}\n    isosurfaces: [{level: 1}]\n" + view +
      "  - name: mean_below\n    trigger: {condition: {field: distance, statistic: mean, below: " +
      number(m.mean - 0.01) + "}}\n    isosurfaces: [{level: 1}]\n" + view;
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scenes)));
  r.add_field("distance", s.data.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  r.close();
  ASSERT_EQ(report.images.size(), 4u);
  EXPECT_EQ(report.images[3].scene, "mean_above");
  EXPECT_EQ(read(dir / "sigmas_v_0000.png"), read(dir / "level_v_0000.png"));
  EXPECT_NE(read(dir / "sigmas_v_0000.png"), read(dir / "lower_v_0000.png"));
}

// What publish hands the writers is the image, not the field: the
// simulation may overwrite its arrays as soon as publish returns.
TEST(Renderer, ArraysMayChangeOncePublishReturns) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("arrays");
  const std::string scene = "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v, eye: [1, 0.5, 4]}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene)));
  r.add_field("distance", s.data.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  const std::vector<float> original = s.data.values;
  std::fill(s.data.values.begin(), s.data.values.end(), 0.0f);  // the simulation moves on
  r.close();

  // The same image rendered and written directly from the original values.
  s.data.values = original;
  vismo::Scene direct;
  direct.isosurfaces.push_back({});
  direct.isosurfaces[0].level = 1.0;
  direct.width = 48;
  direct.height = 24;
  // The view's defaults: the domain's centre, and x up where z (the axis) is the view direction.
  direct.camera = vismo::Camera::perspective({1, 0.5, 4}, {1, 0.5, 0.5}, {1, 0, 0}, 30);
  direct.output = (dir / "direct.png").string();
  vismo::render_blocks(s.data.blocks, direct);
  EXPECT_EQ(read(report.images.at(0).path), read(direct.output));
}

// add_field registers views: the next publish draws the values the
// simulation wrote into its arrays since, without add_field again.
TEST(Renderer, RegisteredViewsShowTheArraysAsTheyAreAtEachPublish) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("views"), copy_dir = fresh_folder("views_copy");
  const std::string scene = "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v, eye: [1, 0.5, 4]}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene)));
  r.add_field("distance", s.data.blocks);
  r.publish(0, 0);
  for (float& v : s.data.values) v += 0.4f;  // the simulation's next step, in place
  r.publish(1, 0);
  r.close();
  const std::vector<float> moved = s.data.values;  // the same values in arrays of their own
  vismo::Renderer fresh(vismo::ConfigSource::text(config(copy_dir, scene)));
  fresh.add_field("distance", vismo::spheres::subdomain_views(moved, s.data.params));
  fresh.publish(1, 0);
  fresh.close();
  EXPECT_NE(read(dir / "s_v_0000.png"), read(dir / "s_v_0001.png"));
  EXPECT_EQ(read(dir / "s_v_0001.png"), read(copy_dir / "s_v_0001.png"));
}

// Scenes that share a field (and one that shares the levels on another
// field), for the surveys one publish shares among its scenes and views.
// Level 0.6 of distance (and 1 of shifted) is active in fewer macro cells
// than level 1, and comes first: "near" handed their survey loses cells.
const std::vector<std::string> kSharingScenes = {
    "  - name: far\n    isosurfaces: [{field: distance, level: 0.6}]\n",
    "  - name: moved\n    isosurfaces: [{field: shifted, level: 1}]\n",
    "  - name: near\n    isosurfaces: [{field: distance, level: 1}]\n",
    "  - name: both\n    isosurfaces: [{field: distance, level: 0.6}, {field: distance, level: 1, opacity: 0.5}]\n",
    "  - name: glow\n    volume: {field: distance, colormap: plasma, range: [0, 2], "
    "gaussian: {centre: 1.0, width: 0.1, peak: 6}, unit_distance: 0.1}\n",
    "  - name: cut\n    slices: [{field: distance, point: [1, 0.5, 0.5], normal: [0, 0, 1]}]\n",
};
const std::vector<std::string> kSharingViews = {"{name: top, eye: [1, 0.5, 4]}", "{name: side, eye: [4, 1.5, 0.5]}",
                                                "{name: low, eye: [1.2, -3, -1]}"};

// Each image of the sharing scenes x views published by a Renderer of its
// own (whose publish surveys nothing but it), into `dir`.
void publish_one_by_one(const fs::path& dir, const std::vector<AnyFieldsByName>& fields) {
  for (const std::string& scene : kSharingScenes)
    for (const std::string& view : kSharingViews) {
      vismo::Renderer alone(vismo::ConfigSource::text(config(dir, scene + "    views: [" + view + "]\n")));
      for (const auto& [name, blocks] : fields) alone.add_field(name, blocks);
      alone.publish(0, 0);
      alone.close();
    }
}

TEST(Renderer, ScenesSharingSurveysPublishTheImagesOfStandaloneRenders) {
  SmallSpheres s;
  std::vector<float> shifted = s.data.values;
  for (float& v : shifted) v += 0.4f;  // level 1 of it is level 0.6 of distance
  const std::vector<AnyFieldsByName> fields = {{"distance", s.data.blocks},
                                               {"shifted", vismo::spheres::subdomain_views(shifted, s.data.params)}};
  std::string scenes, views;
  for (const std::string& view : kSharingViews) views += (views.empty() ? "" : ", ") + view;
  for (const std::string& scene : kSharingScenes) scenes += scene + "    views: [" + views + "]\n";
  const fs::path together = fresh_folder("sharing_together"), alone = fresh_folder("sharing_alone");
  vismo::Renderer r(vismo::ConfigSource::text(config(together, scenes)));
  for (const auto& [name, blocks] : fields) r.add_field(name, blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  r.close();
  publish_one_by_one(alone, fields);
  ASSERT_EQ(report.images.size(), kSharingScenes.size() * kSharingViews.size());
  for (const vismo::PublishedImage& image : report.images) {
    const fs::path file = fs::path(image.path).filename();
    EXPECT_EQ(read(together / file), read(alone / file)) << file;
  }
  // The scenes differ: a survey handed to the wrong levels or field shows.
  EXPECT_NE(read(together / "near_top_0000.png"), read(together / "far_top_0000.png"));
  EXPECT_NE(read(together / "near_top_0000.png"), read(together / "moved_top_0000.png"));
}

TEST(Renderer, SynchronousAndAsynchronousOutputWriteTheSameFiles) {
  SmallSpheres s;
  const fs::path async_dir = fresh_folder("async"), sync_dir = fresh_folder("sync");
  vismo::Renderer a(vismo::ConfigSource::text(config(async_dir, kTwoScenes, ", writer_threads: 2")));
  vismo::Renderer b(vismo::ConfigSource::text(config(sync_dir, kTwoScenes, ", asynchronous: false")));
  a.add_field("distance", s.data.blocks);
  b.add_field("distance", s.data.blocks);
  const vismo::PublishReport ra = a.publish(2, 0), rb = b.publish(2, 0);
  EXPECT_EQ(rb.queued_images, 0u);  // written before publish returned
  a.close();
  ASSERT_EQ(ra.images.size(), rb.images.size());
  for (std::size_t i = 0; i < ra.images.size(); ++i)
    EXPECT_EQ(read(ra.images[i].path), read(rb.images[i].path)) << ra.images[i].path;
}

// output.format names the file's format (its first bytes), an EXR file
// holds the depth channel Z beside R, G, B, A, and output.png_level
// reaches the encoder (level 0 stores the pixels, level 9 compresses them).
TEST(Renderer, WritesTheFormatAndPngLevelTheConfigurationNames) {
  SmallSpheres s;
  const std::string scene = "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  const auto written = [&](const std::string& output) {
    const fs::path dir = fresh_folder("format");
    vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene, output)));
    r.add_field("distance", s.data.blocks);
    const std::string path = r.publish(0, 0).images.at(0).path;
    r.close();
    return read(path);
  };
  const std::vector<std::pair<std::string, std::vector<std::string>>> magic = {
      {"png", {"\x89PNG"}},
      {"jpg", {"\xFF\xD8\xFF"}},
      {"tif", {std::string("II*\0", 4), std::string("MM\0*", 4)}},
      {"exr", {"\x76\x2F\x31\x01"}}};
  for (const auto& [format, starts] : magic) {
    const std::string bytes = written(", format: " + format);
    bool known = false;
    for (const std::string& start : starts) known = known || bytes.rfind(start, 0) == 0;
    EXPECT_TRUE(known) << format << " file starts with " << bytes.substr(0, 4);
    if (format != "exr") continue;
    const std::size_t channels = bytes.find(std::string("channels\0chlist\0", 16));
    ASSERT_NE(channels, std::string::npos);
    EXPECT_NE(bytes.substr(channels, 200).find(std::string("Z\0", 2)), std::string::npos) << "no depth channel";
  }
  EXPECT_GT(written(", png_level: 0").size(), written(", png_level: 9").size());
}

// kTwoScenes with every scene's options.band_rows set to `rows`.
std::string two_scenes_in_bands(int rows) {
  std::string scenes = kTwoScenes, banded;
  std::istringstream lines(scenes);
  for (std::string line; std::getline(lines, line);) {
    banded += line + "\n";
    if (line.find("views:") != std::string::npos) banded += "    options: {band_rows: " + std::to_string(rows) + "}\n";
  }
  return banded;
}

// The bytes of an image file, an EXR header's capDate (the second it was
// written, which two renderers may straddle) blanked.
std::string without_capture_date(std::string bytes) {
  const std::string key("capDate\0string\0", 15);
  const std::size_t at = bytes.find(key);
  if (at != std::string::npos && at + key.size() + 4 + 19 <= bytes.size())
    bytes.replace(at + key.size() + 4, 19, 19, '-');
  return bytes;
}

TEST(Renderer, BandsWriteTheFilesOfWholeImages) {
  SmallSpheres s;
  for (const std::string format : {"png", "exr"}) {
    SCOPED_TRACE(format);
    const fs::path whole_dir = fresh_folder("whole_" + format), band_dir = fresh_folder("bands_" + format);
    const std::string extra = ", format: " + format + ", alpha: true";
    vismo::Renderer whole(vismo::ConfigSource::text(config(whole_dir, two_scenes_in_bands(0), extra)));
    vismo::Renderer bands(vismo::ConfigSource::text(config(band_dir, two_scenes_in_bands(5), extra)));
    whole.add_field("distance", s.data.blocks);
    bands.add_field("distance", s.data.blocks);
    const vismo::PublishReport rw = whole.publish(2, 0), rb = bands.publish(2, 0);
    whole.close();
    bands.close();
    ASSERT_EQ(rw.images.size(), 4u);
    ASSERT_EQ(rw.images.size(), rb.images.size());
    for (std::size_t i = 0; i < rw.images.size(); ++i)
      EXPECT_EQ(without_capture_date(read(rw.images[i].path)), without_capture_date(read(rb.images[i].path)))
          << rw.images[i].path;
  }
}

// In bands, no float image of the whole view is made for an 8-bit format:
// beyond its queued 8-bit pixels, vismo holds less than half a float image
// (one band's float layer, the survey's tables of two 16^3 blocks and
// compositing's buffers), where a whole float layer is 20 bytes a pixel.
TEST(Renderer, BandsHoldOneBandOfFloatPixels) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("band_memory");
  constexpr std::uint64_t kWidth = 1024, kHeight = 512;
  const std::string text = "image: {width: 1024, height: 512}\n"
                           "output: {directory: \"" + dir.string() + "\", name: \"{view}\", queue_depth: 8}\n"
                           "scenes:\n  - name: s\n    isosurfaces: [{level: 1}]\n"
                           "    views: [{name: ring, count: 2, elevation: 20}]\n"
                           "    options: {band_rows: 32}\n";
  vismo::release_composite_buffers();  // what earlier tests left in the block cache
  vismo::Renderer r(vismo::ConfigSource::text(text));
  r.add_field("distance", s.data.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  r.close();
  const std::uint64_t float_image = kWidth * kHeight * (4 + 1) * sizeof(float);
  EXPECT_GE(report.held_bytes, report.queued_bytes);
  EXPECT_LT(report.held_bytes - report.queued_bytes, float_image / 2);
}

// output.directory names a plain file, so every write fails.
struct UnwritableOutput {
  fs::path dir = fresh_folder("failed");
  fs::path not_a_folder = dir / "plain_file";
  UnwritableOutput() { std::ofstream(not_a_folder) << "x"; }
  std::string config(const std::string& extra) const {
    return ::config(not_a_folder, "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n", extra);
  }
};

TEST(Renderer, AFailedWriteSurfacesOnTheNextPublish) {
  SmallSpheres s;
  const UnwritableOutput out;
  // Synchronous: the write of step 0 has failed when publish(0) returns.
  vismo::Renderer r(vismo::ConfigSource::text(out.config(", asynchronous: false")));
  r.add_field("distance", s.data.blocks);
  r.publish(0, 0);
  expect_error_naming([&] { r.publish(1, 0); }, (out.not_a_folder / "s_v_0000.png").string());
}

TEST(Renderer, AFailedAsynchronousWriteSurfacesOnCloseOnce) {
  SmallSpheres s;
  const UnwritableOutput out;
  vismo::Renderer r(vismo::ConfigSource::text(out.config("")));
  r.add_field("distance", s.data.blocks);
  r.publish(0, 0);
  expect_error_naming([&] { r.close(); }, (out.not_a_folder / "s_v_0000.png").string());
  EXPECT_NO_THROW(r.close());  // each error is reported once
}

TEST(Renderer, DropOldestCountsEveryImageItDoesNotWrite) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("drop");
  vismo::Renderer r(vismo::ConfigSource::text(
      config(dir, kTwoScenes, ", queue_depth: 1, when_full: drop_oldest")));
  r.add_field("distance", s.data.blocks);
  std::size_t published = 0;
  vismo::PublishReport last;
  for (int step = 0; step < 6; ++step) {
    last = r.publish(step, step);
    published += last.images.size();
  }
  r.close();
  std::size_t written = 0;
  for (const auto& entry : fs::directory_iterator(dir)) written += entry.path().extension() == ".png";
  EXPECT_EQ(written + last.dropped_images, published);
}

// A FIFO in place of an image file whose reader is open from the start, so
// that its writer opens it at once and blocks only once the pipe is full:
// wait_until_written() returns when the writer is inside that image.
class PipeImageFile {
 public:
  explicit PipeImageFile(fs::path path) : path_(std::move(path)) {
    if (::mkfifo(path_.c_str(), 0600) != 0) ADD_FAILURE() << "mkfifo " << path_;
    fd_ = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK);
    if (fd_ < 0) ADD_FAILURE() << "open " << path_;
  }
  ~PipeImageFile() { drain(); }
  PipeImageFile(const PipeImageFile&) = delete;
  PipeImageFile& operator=(const PipeImageFile&) = delete;
  void wait_until_written() const {
    pollfd p{fd_, POLLIN, 0};
    while (fd_ >= 0 && ::poll(&p, 1, -1) < 0) {
    }
  }
  // Reads to the end of the image, which lets its writer go on.
  void drain() {
    if (fd_ < 0) return;
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) & ~O_NONBLOCK);
    char buffer[1 << 16];
    while (::read(fd_, buffer, sizeof buffer) > 0) {
    }
    ::close(fd_);
    fd_ = -1;
  }

 private:
  fs::path path_;
  int fd_ = -1;
};

// With the writer held inside step 0's image (a pipe larger than its
// buffer: PNG level 0), step 1's three images meet a queue of depth 1: the
// first two are dropped, the newest is kept, and both drops are counted.
TEST(Renderer, DropOldestDropsTheOldestQueuedImagesAndCountsThem) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("drop_oldest");
  const std::string text =
      "image: {width: 512, height: 256}\n"
      "output: {directory: \"" + dir.string() + "\", name: \"{scene}_{view}\", png_level: 0, queue_depth: 1, "
      "when_full: drop_oldest}\n"
      "scenes:\n"
      "  - name: first\n    trigger: {at_steps: [0]}\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n"
      "  - name: many\n    trigger: {at_steps: [1]}\n    isosurfaces: [{level: 1}]\n"
      "    views: [{name: ring, count: 3}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(text));
  PipeImageFile held(dir / "first_v.png");  // destroyed before the renderer, which waits for it
  r.add_field("distance", s.data.blocks);
  ASSERT_EQ(r.publish(0, 0).images.size(), 1u);
  held.wait_until_written();
  const vismo::PublishReport report = r.publish(1, 0);
  ASSERT_EQ(report.images.size(), 3u);
  EXPECT_EQ(report.dropped_images, 2u);
  EXPECT_EQ(report.queued_images, 2u);  // the held image and the newest
  held.drain();
  r.close();
  EXPECT_FALSE(fs::exists(dir / "many_ring_0.png"));
  EXPECT_FALSE(fs::exists(dir / "many_ring_1.png"));
  EXPECT_EQ(read(dir / "many_ring_2.png").substr(1, 3), "PNG");
}

// Each way a write fails, set up in the output folder once the renderer
// made it: the error of close (asynchronous) and of the next publish
// (synchronous) names the image's path.
TEST(Renderer, EachKindOfFailedWriteIsAnErrorNamingThePath) {
  SmallSpheres s;
  const std::string scene = "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  const std::vector<std::pair<std::string, std::function<void(const fs::path&)>>> faults = {
      {"missing folder", [](const fs::path& dir) { fs::remove_all(dir); }},
      {"a name that is a folder", [](const fs::path& dir) { fs::create_directory(dir / "s_v_0000.png"); }},
      {"disk full", [](const fs::path& dir) { fs::create_symlink("/dev/full", dir / "s_v_0000.png"); }},
      {"no permission", [](const fs::path& dir) { fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec); }},
  };
  for (const auto& [fault, make] : faults) {
    if (fault == "no permission" && ::geteuid() == 0) continue;  // root writes anyway
    for (const bool asynchronous : {true, false}) {
      SCOPED_TRACE(fault + (asynchronous ? ", asynchronous" : ", synchronous"));
      const fs::path dir = fresh_folder("fault") / "out";
      const std::string extra = asynchronous ? "" : ", asynchronous: false";
      vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene, extra)));
      r.add_field("distance", s.data.blocks);
      make(dir);
      r.publish(0, 0);
      const std::string path = (dir / "s_v_0000.png").string();
      if (asynchronous) expect_error_naming([&] { r.close(); }, path);
      else expect_error_naming([&] { r.publish(1, 0); }, path);
      if (fs::exists(dir)) fs::permissions(dir, fs::perms::owner_all);
    }
  }
}

TEST(Renderer, UnknownFieldIsNamedWithItsScene) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("unknown_field");
  const std::string scene = "  - name: s\n    isosurfaces: [{field: density, level: 1}]\n    views: [{name: v}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene)));
  r.add_field("distance", s.data.blocks);
  try {
    r.publish(0, 0);
    FAIL();
  } catch (const vismo::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("scenes[0] 's'.isosurfaces[0].field: no field 'density'"), std::string::npos)
        << e.what();
  }
}

// Only the due scenes are bound and built: a scene on a field not yet
// registered is an error at its own step only.
TEST(Renderer, OnlyTheDueScenesAreBuilt) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("only_due");
  const std::string scenes =
      "  - name: now\n    isosurfaces: [{field: distance, level: 1}]\n    views: [{name: v}]\n"
      "  - name: later\n    trigger: {at_steps: [5]}\n    isosurfaces: [{field: density, level: 1}]\n"
      "    views: [{name: v}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scenes)));
  r.add_field("distance", s.data.blocks);
  EXPECT_EQ(r.publish(0, 0).images.size(), 1u);
  EXPECT_THROW(r.publish(5, 0), vismo::InvalidArgument);
  r.add_field("density", s.data.blocks);
  EXPECT_EQ(r.publish(5, 0).images.size(), 2u);
}

void write_file(const fs::path& path, const std::string& text, int seconds_later) {
  std::ofstream(path, std::ios::trunc) << text;
  // A distinct modification time even on file systems with coarse clocks.
  fs::last_write_time(path, fs::file_time_type::clock::now() + std::chrono::seconds(seconds_later));
}

TEST(Renderer, ReReadsAChangedFileAndKeepsTheLastGoodOneOnABadEdit) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("reload");
  const fs::path file = dir / "vismo.yaml";
  const auto scene = [](const std::string& name) {
    return "  - name: " + name + "\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  };
  write_file(file, config(dir, scene("first")), 0);
  vismo::Renderer r(vismo::ConfigSource::file(file.string()));
  std::vector<std::string> warnings;
  r.set_log([&](vismo::LogLevel level, const std::string& m) {
    if (level == vismo::LogLevel::warning) warnings.push_back(m);
  });
  r.add_field("distance", s.data.blocks);
  EXPECT_EQ(r.publish(0, 0).images.at(0).scene, "first");
  write_file(file, config(dir, scene("second")), 2);
  EXPECT_EQ(r.publish(1, 0).images.at(0).scene, "second");
  write_file(file, config(dir, scene("third")) + "    fov: 30\n", 4);  // a key where none belongs
  EXPECT_EQ(r.publish(2, 0).images.at(0).scene, "second");
  EXPECT_EQ(r.publish(3, 0).images.at(0).scene, "second");
  ASSERT_EQ(warnings.size(), 1u);  // reported once
  EXPECT_NE(warnings[0].find("vismo.yaml:"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("keeping the last good configuration"), std::string::npos) << warnings[0];
  write_file(file, config(dir, scene("fourth")), 6);
  EXPECT_EQ(r.publish(4, 0).images.at(0).scene, "fourth");
}

TEST(Renderer, ACallFromInsideAnotherCallIsRefused) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("reentry");
  const fs::path file = dir / "vismo.yaml";
  const std::string scene = "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  write_file(file, config(dir, scene), 0);
  vismo::Renderer r(vismo::ConfigSource::file(file.string()));
  r.add_field("distance", s.data.blocks);
  r.set_log([&](vismo::LogLevel, const std::string&) { (void)r.due(0, 0); });
  write_file(file, config(dir, scene) + "bogus: 1\n", 2);  // publish logs a warning
  try {
    r.publish(0, 0);
    FAIL() << "the nested call was not refused";
  } catch (const vismo::Error& e) {
    EXPECT_NE(std::string(e.what()).find("Renderer::due: another call"), std::string::npos) << e.what();
  }
}

TEST(Renderer, MayBeHandedToAnotherThreadBetweenCalls) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("handover");
  const std::string scene = "  - name: s\n    isosurfaces: [{level: 1}]\n    views: [{name: v}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene)));
  r.add_field("distance", s.data.blocks);
  std::size_t images = 0;
  std::thread other([&] { images = r.publish(0, 0).images.size(); });
  other.join();
  r.close();
  EXPECT_EQ(images, 1u);
}

// One row per image: time, the view's angles, step and view, each
// isosurface's level as drawn (a sigmas level follows the field from step
// to step), and the image's file.
TEST(Renderer, CinemaSceneWritesADatabaseRowPerImage) {
  SmallSpheres s;
  const fs::path dir = fresh_folder("cinema");
  const std::string scene =
      "  - name: db\n    cinema: true\n    isosurfaces: [{level: 1}, {sigmas: 0}]\n"
      "    views: [{name: ring, count: 4, elevation: 30}, {name: side, eye: [1, -3, 0.5]}]\n";
  vismo::Renderer r(vismo::ConfigSource::text(config(dir, scene)));
  r.add_field("distance", s.data.blocks);
  vismo::SerialCommunicator one;
  const double mean_before = vismo::global_field_moments(one, s.data.blocks).mean;
  r.publish(0, 0.0);
  for (float& v : s.data.values) v += 0.25f;  // the mean moves, and the sigmas level with it
  r.publish(1, 0.5);
  r.close();
  std::istringstream table(read(dir / "db.cdb" / "data.csv"));
  std::string line;
  std::getline(table, line);
  EXPECT_EQ(line, "time,phi,theta,step,view,level_0,level_1,FILE");
  std::vector<std::string> rows;
  while (std::getline(table, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 10u);
  char mean[32];
  std::snprintf(mean, sizeof mean, "%.9g", mean_before);
  EXPECT_EQ(rows[1], "0,90,30,0,ring_1,1," + std::string(mean) + ",db_ring_1_0000.png");
  std::snprintf(mean, sizeof mean, "%.9g", vismo::global_field_moments(one, s.data.blocks).mean);
  // The eye straight along -y of the target.
  EXPECT_EQ(rows[9], "0.5,-90,0,1,side,1," + std::string(mean) + ",db_side_0001.png");
  for (const std::string& row : rows)
    EXPECT_TRUE(fs::exists(dir / "db.cdb" / row.substr(row.rfind(',') + 1))) << row;
}

TEST(Renderer, ABadConfigurationIsAConfigError) {
  EXPECT_THROW(vismo::Renderer(vismo::ConfigSource::text("scenes: 3\n")), vismo::ConfigError);
  EXPECT_THROW(vismo::Renderer(vismo::ConfigSource::file("/nonexistent/vismo.yaml")), vismo::ConfigError);
}

}  // namespace
