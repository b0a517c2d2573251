// vismo::Renderer across MPI ranks: one subdomain of the spheres per rank,
// images written once, and every error (configuration, write, bad edit)
// reported alike on every rank.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "error_message.hpp"
#include "spheres.hpp"
#include "vismo/composite.hpp"
#include "mpi_test_main.hpp"
#include "vismo/mpi/communicator.hpp"
#include "vismo/renderer.hpp"

namespace {

namespace fs = std::filesystem;
vismo::MpiCommunicator* g_comm = nullptr;
vismo::Communicator& comm() { return *g_comm; }

// One folder for every rank: rank 0 makes it and tells the others.
fs::path shared_folder(const std::string& name) {
  std::string path;
  if (comm().rank() == 0) {
    path = (fs::temp_directory_path() / ("vismo_renderer_mpi_" + name + "_" + std::to_string(::getpid()))).string();
    fs::remove_all(path);
    fs::create_directories(path);
  }
  vismo::ByteBuffer message(path.size());
  if (!path.empty()) std::memcpy(message.data(), path.data(), path.size());  // other ranks hold no bytes yet
  comm().broadcast(message, 0);
  comm().barrier();
  return std::string(reinterpret_cast<const char*>(message.data()), message.size());
}

// This rank's subdomain of P = ranks spheres subdomains of 16^3 nodes.
struct RankSpheres {
  vismo::spheres::Params params = [] {
    vismo::spheres::Params p = vismo::spheres::with_size(16, 1, 1.0);
    p.P = comm().size();
    return p;
  }();
  std::vector<float> values = vismo::spheres::make_subdomain(params);
  std::vector<vismo::AnyField> blocks{vismo::spheres::subdomain_view(values, params, comm().rank())};
};

std::string config(const fs::path& dir, const std::string& output_extra = "") {
  return "image: {width: 40, height: 20}\n"
         "output: {directory: \"" + dir.string() + "\"" + output_extra + "}\n"
         "scenes:\n  - name: s\n    isosurfaces: [{field: distance, level: 1}]\n"
         "    views: [{name: ring, count: 3}]\n";
}

// Every rank's message, so a test can check they agree.
std::vector<std::string> every_rank(const std::string& mine) {
  vismo::ByteBuffer message(mine.size());
  std::memcpy(message.data(), mine.data(), mine.size());
  std::vector<std::string> out;
  for (const vismo::ByteBuffer& b : comm().allgather(message))
    out.emplace_back(reinterpret_cast<const char*>(b.data()), b.size());
  return out;
}

void expect_same_everywhere(const std::string& mine, const std::string& expected_part) {
  EXPECT_NE(mine.find(expected_part), std::string::npos) << mine;
  for (const std::string& other : every_rank(mine)) EXPECT_EQ(other, mine);
}

TEST(RendererMpi, EveryRankPublishesTheSameImagesAndImageKIsWrittenByRankKModRanks) {
  RankSpheres s;
  const fs::path dir = shared_folder("publish");
  // Synchronous, so that the rank writing an image spends output time on it.
  vismo::Renderer r(comm(), vismo::ConfigSource::text(config(dir, ", asynchronous: false")));
  r.add_field("distance", s.blocks);
  const vismo::PublishReport report = r.publish(3, 0.5);
  r.close();
  ASSERT_EQ(report.images.size(), 3u);
  expect_same_everywhere(report.images[2].path, "s_ring_2_000003.png");
  // Image k is finished and written by rank k mod ranks.
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(report.images[k].writer_rank, static_cast<int>(k) % comm().size());
    const bool mine = comm().rank() == report.images[k].writer_rank;
    EXPECT_EQ(report.images[k].stats.stages.output > 0, mine) << "image " << k << " on rank " << comm().rank();
    if (mine) {
      EXPECT_TRUE(fs::exists(report.images[k].path));
    }
  }
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Level 0.6 is active in fewer macro cells than level 1 and comes first:
// a survey handed to "near" for the wrong levels loses cells.
const std::vector<std::string> kSharingScenes = {
    "  - name: far\n    isosurfaces: [{field: distance, level: 0.6}]\n",
    "  - name: near\n    isosurfaces: [{field: distance, level: 1}]\n",
    "  - name: glow\n    volume: {field: distance, colormap: plasma, range: [0, 2], "
    "gaussian: {centre: 1.0, width: 0.1, peak: 6}, unit_distance: 0.1}\n",
};
const std::vector<std::string> kSharingViews = {"{name: top, eye: [1, 0.5, 4]}", "{name: low, eye: [1.2, -3, -1]}"};

std::string sharing_config(const fs::path& dir, const std::string& scenes) {
  return "image: {width: 40, height: 20}\noutput: {directory: \"" + dir.string() +
         "\", asynchronous: false}\nscenes:\n" + scenes;
}

TEST(RendererMpi, ScenesSharingSurveysPublishTheImagesOfStandaloneRenders) {
  RankSpheres s;
  const fs::path together = shared_folder("sharing_together"), alone = shared_folder("sharing_alone");
  std::string scenes, views;
  for (const std::string& view : kSharingViews) views += (views.empty() ? "" : ", ") + view;
  for (const std::string& scene : kSharingScenes) scenes += scene + "    views: [" + views + "]\n";
  vismo::Renderer r(comm(), vismo::ConfigSource::text(sharing_config(together, scenes)));
  r.add_field("distance", s.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  r.close();
  for (const std::string& scene : kSharingScenes)
    for (const std::string& view : kSharingViews) {
      vismo::Renderer one(comm(), vismo::ConfigSource::text(sharing_config(alone, scene + "    views: [" + view + "]\n")));
      one.add_field("distance", s.blocks);
      one.publish(0, 0);
      one.close();
    }
  comm().barrier();
  ASSERT_EQ(report.images.size(), kSharingScenes.size() * kSharingViews.size());
  for (const vismo::PublishedImage& image : report.images) {
    const fs::path file = fs::path(image.path).filename();
    EXPECT_FALSE(read(together / file).empty()) << file;
    EXPECT_EQ(read(together / file), read(alone / file)) << file;
  }
}

// The last rank registers the field without blocks; elements that name no
// field still mean it there, so every rank renders alike.
TEST(RendererMpi, ARankWithoutBlocksPublishesWithTheOthers) {
  RankSpheres s;
  const fs::path dir = shared_folder("no_blocks");
  const std::string text = "output: {directory: \"" + dir.string() + "\"}\nimage: {width: 40, height: 20}\n"
                           "scenes:\n  - name: s\n    isosurfaces: [{sigmas: 0}]\n    views: [{name: v}]\n";
  vismo::Renderer r(comm(), vismo::ConfigSource::text(text));
  const bool last = comm().rank() == comm().size() - 1;
  r.add_field("distance", last ? std::vector<vismo::AnyField>{} : s.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  r.close();
  ASSERT_EQ(report.images.size(), 1u);
  expect_same_everywhere(report.images[0].path, "s_v_000000.png");
}

// A field registered on some ranks only: every rank throws, none waits.
TEST(RendererMpi, AFieldMissingOnOneRankIsAnErrorOnEveryRank) {
  RankSpheres s;
  const fs::path dir = shared_folder("missing_field");
  vismo::Renderer r(comm(), vismo::ConfigSource::text(config(dir)));
  if (comm().rank() != 1) r.add_field("distance", s.blocks);
  std::string message;
  try {
    r.publish(0, 0);
  } catch (const vismo::Error& e) {
    message = e.what();
  }
  expect_same_everywhere(message, "rank 1 of " + std::to_string(comm().size()) + ": scenes[0] 's'");
}

TEST(RendererMpi, AnImageRankOutsideTheRanksIsAnErrorOnEveryRank) {
  RankSpheres s;
  vismo::Scene scene;
  scene.isosurfaces.push_back({});
  scene.isosurfaces[0].level = 1.0;
  scene.width = 16;
  scene.height = 8;
  vismo::CompositeOptions options;
  options.image_rank = comm().size();
  std::string message;
  try {
    vismo::render_distributed(comm(), s.blocks, scene, options);
  } catch (const vismo::Error& e) {
    message = e.what();
  }
  expect_same_everywhere(message, "composite options.image_rank must lie in [0, " + std::to_string(comm().size()));
}

TEST(RendererMpi, ABadConfigurationIsTheSameConfigErrorOnEveryRank) {
  std::string message;
  try {
    vismo::Renderer r(comm(), vismo::ConfigSource::text("scenes:\n  - name: s\n    isosurface: []\n"));
  } catch (const vismo::ConfigError& e) {
    message = e.what();
  }
  expect_same_everywhere(message, "did you mean 'isosurfaces'?");
}

TEST(RendererMpi, AMissingFileIsTheSameConfigErrorOnEveryRank) {
  std::string message;
  try {
    vismo::Renderer r(comm(), vismo::ConfigSource::file("/nonexistent-vismo/vismo.yaml"));
  } catch (const vismo::ConfigError& e) {
    message = e.what();
  }
  expect_same_everywhere(message, "/nonexistent-vismo/vismo.yaml: cannot be opened");
}

TEST(RendererMpi, AFailedWriteOnRankZeroReachesEveryRank) {
  RankSpheres s;
  const fs::path dir = shared_folder("failed");
  if (comm().rank() == 0) std::ofstream(dir / "plain_file") << "x";
  comm().barrier();
  vismo::Renderer r(comm(), vismo::ConfigSource::text(config(dir / "plain_file", ", asynchronous: false")));
  r.add_field("distance", s.blocks);
  r.publish(0, 0);
  const std::string message = vismo_test::message_of([&] { r.publish(1, 0); });
  // Image 0 is rank 0's, the lowest failing rank, whose message all ranks see.
  expect_same_everywhere(message, "rank 0 of " + std::to_string(comm().size()) + ": ");
  EXPECT_NE(message.find((dir / "plain_file" / "s_ring_0_000000.png").string()), std::string::npos) << message;
}

// Image 1 is rank 1's to write, and its name is a folder: only rank 1
// fails, and every rank throws rank 1's error, naming the path.
TEST(RendererMpi, AFailedWriteOnRankOneReachesEveryRank) {
  RankSpheres s;
  const fs::path dir = shared_folder("failed_on_one");
  const fs::path image = dir / "s_ring_1_000000.png";
  if (comm().rank() == 0) fs::create_directory(image);
  comm().barrier();
  vismo::Renderer r(comm(), vismo::ConfigSource::text(config(dir, ", asynchronous: false")));
  r.add_field("distance", s.blocks);
  const vismo::PublishReport report = r.publish(0, 0);
  ASSERT_EQ(report.images.at(1).writer_rank, 1);
  const std::string message = vismo_test::message_of([&] { r.publish(1, 0); });
  expect_same_everywhere(message, "rank 1 of " + std::to_string(comm().size()) + ": ");
  EXPECT_NE(message.find(image.string()), std::string::npos) << message;
  EXPECT_TRUE(fs::exists(dir / "s_ring_0_000000.png"));  // the other ranks' images are written
}

TEST(RendererMpi, ABadEditIsReportedOnceOnEveryRank) {
  RankSpheres s;
  const fs::path dir = shared_folder("edit");
  const fs::path file = dir / "vismo.yaml";
  if (comm().rank() == 0) std::ofstream(file) << config(dir);
  comm().barrier();
  vismo::Renderer r(comm(), vismo::ConfigSource::file(file.string()));
  int warnings = 0;
  r.set_log([&](vismo::LogLevel level, const std::string&) { warnings += level == vismo::LogLevel::warning; });
  r.add_field("distance", s.blocks);
  if (comm().rank() == 0) {
    std::ofstream(file, std::ios::trunc) << config(dir) << "    fov: 1\n";
    fs::last_write_time(file, fs::file_time_type::clock::now() + std::chrono::seconds(2));
  }
  comm().barrier();
  EXPECT_EQ(r.publish(0, 0).images.size(), 3u);  // the last good configuration
  EXPECT_EQ(r.publish(1, 0).images.size(), 3u);
  r.close();
  EXPECT_EQ(warnings, 1);
}

}  // namespace

int main(int argc, char** argv) { return vismo::testing::run_mpi_tests(argc, argv, g_comm); }
