// Every YAML example of docs/config.md renders through
// synthetic_spheres --config on a small spheres dataset and writes images.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "markdown_yaml.hpp"

namespace {

namespace fs = std::filesystem;

std::size_t images_under(const fs::path& dir) {
  std::size_t n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    n += ext == ".png" || ext == ".exr" || ext == ".jpg" || ext == ".tif";
  }
  return n;
}

TEST(ConfigExamples, EachRendersThroughSyntheticSpheres) {
  std::ifstream doc(fs::path(VISMO_SOURCE_DIR) / "docs" / "config.md");
  std::ostringstream text;
  text << doc.rdbuf();
  const std::vector<std::string> examples = yaml_blocks(text.str());
  ASSERT_GE(examples.size(), 3u);
  for (std::size_t i = 0; i < examples.size(); ++i) {
    SCOPED_TRACE("docs/config.md yaml example " + std::to_string(i + 1));
    const fs::path dir = fs::temp_directory_path() / ("vismo_config_example_" + std::to_string(i) + "_" +
                                                      std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    std::ofstream(dir / "vismo.yaml") << examples[i];
    // Relative output folders land in `dir`; n = 12 keeps every example cheap.
    // The app initialises MPI, which leaks at exit by design: no leak check.
    const std::string command = "cd '" + dir.string() + "' && ASAN_OPTIONS=detect_leaks=0 '" + SYNTHETIC_SPHERES +
                                "' --n 12 --config vismo.yaml > log.txt 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();
    EXPECT_GT(images_under(dir), 0u);
    fs::remove_all(dir);
  }
}

}  // namespace
