// A process that does not link OpenImageIO (like most host simulations'
// ranks) writes images through the module libvismo loads on first use.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>

#include "vismo/vismo.hpp"

namespace {

TEST(ImageWriterModule, LoadsOnRequestAndWritesAPng) {
  EXPECT_NO_THROW(vismo::load_image_writer());
  vismo::Image image(5, 3);
  for (std::size_t p = 0; p < image.pixel_count(); ++p) image.rgba()[4 * p + 3] = 1.0f;
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("vismo_module_" + std::to_string(getpid()) + ".png");
  vismo::write_image(image, path.string());
  std::array<unsigned char, 8> head{};
  std::ifstream(path, std::ios::binary).read(reinterpret_cast<char*>(head.data()), head.size());
  const std::array<unsigned char, 8> png_signature{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  EXPECT_EQ(head, png_signature);
  std::filesystem::remove(path);
}

TEST(ImageWriterModule, ErrorsFromTheModuleAreVismoErrorsNamingThePath) {
  vismo::Image image(2, 2);
  EXPECT_THROW(vismo::write_image(image, "/no-such-directory/x.png"), vismo::IoError);
  try {
    vismo::write_image(image, "/no-such-directory/x.png");
  } catch (const vismo::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/no-such-directory/x.png"), std::string::npos) << e.what();
  }
}

}  // namespace
