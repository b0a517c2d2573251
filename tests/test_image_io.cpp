// write_image: PNG and other 8-bit files read back with OpenImageIO hold linear * 255 rounded, EXR
// holds float R, G, B, A and Z (depth), and unwritable paths or unknown formats throw IoError.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "scratch_directory.hpp"
#include "vismo/detail/image_bytes.hpp"
#include "vismo/vismo.hpp"

namespace {

namespace fs = std::filesystem;

using ImageIo = vismo_test::ScratchDirectory;

// A 7x5 image (odd sizes catch row-stride mistakes) whose every channel has its own byte value, each
// stored as a linear value within 0.4/255 of byte/255 (so the rounding is unambiguous), some beyond
// [0, 1] to check clamping. `expected` gets the bytes a reader must see, 4 per pixel.
vismo::Image make_test_image(std::vector<std::uint8_t>& expected) {
  vismo::Image image(7, 5);
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> jitter(-0.4f, 0.4f);
  expected.assign(4 * image.pixel_count(), 0);
  for (std::size_t i = 0; i < 4 * image.pixel_count(); ++i) {
    const int b = byte(rng);
    image.rgba()[i] = (static_cast<float>(b) + jitter(rng)) / 255.0f;
    expected[i] = static_cast<std::uint8_t>(b);
  }
  // Edge values: exact half rounds up (lround), out-of-range values clamp.
  const float specials[] = {0.0f, 1.0f, 0.5f, -0.3f, 1.7f, 1.0f / 255.0f, 254.5f / 255.0f, -0.0f};
  const std::uint8_t special_bytes[] = {0, 255, 128, 0, 255, 1, 255, 0};
  for (std::size_t s = 0; s < std::size(specials); ++s) {
    image.rgba()[s] = specials[s];
    expected[s] = special_bytes[s];
  }
  for (std::size_t p = 0; p < image.pixel_count(); ++p)
    image.depth()[p] = p % 3 == 0 ? std::numeric_limits<float>::infinity() : 0.5f + static_cast<float>(p);
  return image;
}

struct ReadBack {
  int width = 0, height = 0, channels = 0;
  std::vector<std::string> channel_names;
  OIIO::TypeDesc format;
  int alpha_channel = -1, z_channel = -1;
};

template <class T>
ReadBack read_back(const std::string& path, OIIO::TypeDesc type, std::vector<T>& pixels) {
  ReadBack r;
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    ADD_FAILURE() << "OpenImageIO cannot open '" << path << "': " << OIIO::geterror();
    return r;
  }
  const OIIO::ImageSpec& spec = in->spec();
  r.width = spec.width;
  r.height = spec.height;
  r.channels = spec.nchannels;
  r.channel_names = spec.channelnames;
  r.format = spec.format;
  r.alpha_channel = spec.alpha_channel;
  r.z_channel = spec.z_channel;
  pixels.assign(static_cast<std::size_t>(spec.width) * spec.height * spec.nchannels, T{});
  EXPECT_TRUE(in->read_image(0, 0, 0, spec.nchannels, type, pixels.data())) << in->geterror();
  in->close();
  return r;
}

TEST_F(ImageIo, PngHoldsLinearTimes255RoundedRgb) {
  std::vector<std::uint8_t> expected;
  const vismo::Image image = make_test_image(expected);
  vismo::write_image(image, path("rgb.png"));
  std::vector<std::uint8_t> px;
  const ReadBack r = read_back(path("rgb.png"), OIIO::TypeDesc::UINT8, px);
  EXPECT_EQ(r.width, 7);
  EXPECT_EQ(r.height, 5);
  ASSERT_EQ(r.channels, 3);  // alpha is off by default: the image is flattened onto its background
  EXPECT_EQ(r.format, OIIO::TypeDesc::UINT8);
  for (std::size_t p = 0; p < image.pixel_count(); ++p)
    for (int c = 0; c < 3; ++c)
      ASSERT_EQ(px[3 * p + c], expected[4 * p + c])
          << "pixel " << p % 7 << ", " << p / 7 << " channel " << c << " value " << image.rgba()[4 * p + c];
}

TEST_F(ImageIo, PngWithAlphaStoresStraightColourThatReadsBackPremultiplied) {
  // vismo's colour is premultiplied; PNG stores straight (unassociated) colour, so OpenImageIO divides
  // by alpha on writing and multiplies again on reading. The round trip rounds twice: within one step.
  vismo::Image image(9, 4);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    const float alpha = p == 0 ? 0.0f : (p == 1 ? 1.0f : unit(rng));
    for (int c = 0; c < 3; ++c) image.rgba()[4 * p + c] = alpha * unit(rng);  // valid premultiplied colour
    image.rgba()[4 * p + 3] = alpha;
  }
  vismo::ImageWriteOptions options;
  options.alpha = true;
  vismo::write_image(image, path("rgba.png"), options);
  std::vector<std::uint8_t> px;
  const ReadBack r = read_back(path("rgba.png"), OIIO::TypeDesc::UINT8, px);
  ASSERT_EQ(r.channels, 4);
  EXPECT_EQ(r.width, 9);
  EXPECT_EQ(r.height, 4);
  EXPECT_EQ(r.alpha_channel, 3);
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    const float* v = image.rgba() + 4 * p;
    ASSERT_EQ(px[4 * p + 3], std::lround(v[3] * 255.0f)) << "alpha of pixel " << p;
    for (int c = 0; c < 3; ++c)
      ASSERT_NEAR(px[4 * p + c], std::lround(v[c] * 255.0f), 1) << "pixel " << p << " channel " << c;
  }
  // An opaque pixel is stored exactly.
  for (int c = 0; c < 4; ++c) EXPECT_EQ(px[4 + c], std::lround(image.rgba()[4 + c] * 255.0f));
}

TEST_F(ImageIo, PngCompressionLevelDoesNotChangePixels) {
  std::vector<std::uint8_t> expected;
  const vismo::Image image = make_test_image(expected);
  std::vector<std::uint8_t> reference;
  for (const int level : {0, 1, 9, -5, 42}) {  // out-of-range levels are clamped to [0, 9]
    SCOPED_TRACE("level " + std::to_string(level));
    vismo::ImageWriteOptions options;
    options.png_compression = level;
    const std::string file = path("level" + std::to_string(level) + ".png");
    vismo::write_image(image, file, options);
    std::vector<std::uint8_t> px;
    read_back(file, OIIO::TypeDesc::UINT8, px);
    if (reference.empty()) reference = px;
    EXPECT_EQ(px, reference);
  }
}

TEST_F(ImageIo, LosslessEightBitFormatsRoundTrip) {
  std::vector<std::uint8_t> expected;
  const vismo::Image image = make_test_image(expected);
  for (const std::string ext : {".tif", ".bmp"}) {
    SCOPED_TRACE(ext);
    vismo::write_image(image, path("image" + ext));
    std::vector<std::uint8_t> px;
    const ReadBack r = read_back(path("image" + ext), OIIO::TypeDesc::UINT8, px);
    ASSERT_EQ(r.channels, 3);
    EXPECT_EQ(r.width, 7);
    EXPECT_EQ(r.height, 5);
    for (std::size_t p = 0; p < image.pixel_count(); ++p)
      for (int c = 0; c < 3; ++c)
        ASSERT_EQ(px[3 * p + c], expected[4 * p + c]) << "pixel " << p << " channel " << c;
  }
}

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// What the in-situ output queue holds instead of the float image: its
// 8-bit pixels, which write to the very file the image writes.
TEST_F(ImageIo, EightBitPixelsWriteTheFileTheImageWrites) {
  std::vector<std::uint8_t> expected;
  const vismo::Image image = make_test_image(expected);
  for (const bool alpha : {false, true}) {
    for (const std::string ext : {".png", ".tif", ".jpg"}) {
      SCOPED_TRACE(ext + (alpha ? " with alpha" : ""));
      vismo::ImageWriteOptions options;
      options.alpha = alpha;
      const vismo::detail::ImageBytes pixels = vismo::detail::image_bytes(image, alpha ? 4 : 3);
      ASSERT_EQ(pixels.bytes.size(), (alpha ? 4u : 3u) * image.pixel_count());
      if (alpha) {
        EXPECT_TRUE(std::equal(expected.begin(), expected.end(), pixels.bytes.begin()));
      }
      vismo::write_image(image, path("image" + ext), options);
      vismo::detail::write_image_bytes(pixels, path("pixels" + ext), options);
      const std::string written = file_bytes(path("image" + ext));
      ASSERT_FALSE(written.empty());
      EXPECT_EQ(file_bytes(path("pixels" + ext)), written);
    }
  }
  EXPECT_THROW(vismo::detail::write_image_bytes(vismo::detail::image_bytes(image, 3), path("float.exr"), {}),
               vismo::InvalidArgument);
  EXPECT_THROW(vismo::detail::write_image_bytes(vismo::detail::ImageBytes{}, path("empty.png"), {}),
               vismo::InvalidArgument);
}

TEST_F(ImageIo, JpegHasTheImageSize) {
  std::vector<std::uint8_t> expected;
  const vismo::Image image = make_test_image(expected);
  vismo::write_image(image, path("image.jpg"));
  std::vector<std::uint8_t> px;
  const ReadBack r = read_back(path("image.jpg"), OIIO::TypeDesc::UINT8, px);
  EXPECT_EQ(r.width, 7);
  EXPECT_EQ(r.height, 5);
  EXPECT_EQ(r.channels, 3);
}

TEST_F(ImageIo, ExrHoldsFloatRgbaAndDepth) {
  std::vector<std::uint8_t> unused;
  const vismo::Image image = make_test_image(unused);
  vismo::write_image(image, path("image.exr"));
  std::vector<float> px;
  const ReadBack r = read_back(path("image.exr"), OIIO::TypeDesc::FLOAT, px);
  EXPECT_EQ(r.width, 7);
  EXPECT_EQ(r.height, 5);
  ASSERT_EQ(r.channels, 5);
  EXPECT_EQ(r.channel_names, (std::vector<std::string>{"R", "G", "B", "A", "Z"}));
  EXPECT_EQ(r.format, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(r.alpha_channel, 3);
  EXPECT_EQ(r.z_channel, 4);
  // Float values are stored as they are: not clamped, not rounded; depth keeps +inf where nothing was hit.
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    for (int c = 0; c < 4; ++c)
      ASSERT_EQ(px[5 * p + c], image.rgba()[4 * p + c]) << "pixel " << p << " channel " << c;
    ASSERT_EQ(px[5 * p + 4], image.depth()[p]) << "depth of pixel " << p;
  }
}

TEST_F(ImageIo, RenderWritesTheImageItReturns) {
  // The scene's output path goes through the same writer: the file must hold the returned image.
  std::vector<float> values(6 * 6 * 6);
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i)
        values[static_cast<std::size_t>(i + 6 * (j + 6 * k))] =
            static_cast<float>(std::hypot(i - 2.5, j - 2.5, k - 2.5));
  const vismo::FieldView<float> field(values.data(), {6, 6, 6});
  vismo::Scene scene;
  scene.isosurfaces.push_back({2.0});
  scene.width = 20;
  scene.height = 12;
  scene.background = {0.1f, 0.2f, 0.3f};
  scene.camera = vismo::Camera::perspective({2.5, 2.5, 14}, {2.5, 2.5, 2.5}, {0, 1, 0}, 30);
  scene.output = path("render.png");
  const vismo::RenderResult result = vismo::render_blocks({vismo::AnyField{field}}, scene);
  std::vector<std::uint8_t> px;
  const ReadBack r = read_back(scene.output, OIIO::TypeDesc::UINT8, px);
  ASSERT_EQ(r.width, 20);
  ASSERT_EQ(r.height, 12);
  ASSERT_EQ(r.channels, 3);
  int surface_pixels = 0;
  for (std::size_t p = 0; p < result.image.pixel_count(); ++p) {
    surface_pixels += std::isfinite(result.image.depth()[p]) ? 1 : 0;
    for (int c = 0; c < 3; ++c) {
      const float v = std::clamp(result.image.rgba()[4 * p + c], 0.0f, 1.0f);
      ASSERT_EQ(px[3 * p + c], static_cast<std::uint8_t>(std::lround(v * 255.0f))) << "pixel " << p;
    }
  }
  EXPECT_GT(surface_pixels, 10);
  EXPECT_EQ(px[0], 26);  // the corner shows the background, 0.1 * 255 = 25.5 -> 26
  EXPECT_GT(result.stats.stages.output, 0.0);
}

TEST_F(ImageIo, RenderWritesWithTheScenesOutputOptions) {
  // Level 0 stores the rows (at least 3 bytes a pixel); level 9 compresses
  // the flat background to a fraction of that. The pixels are the same.
  std::vector<float> values(6 * 6 * 6);
  for (std::size_t m = 0; m < values.size(); ++m) values[m] = static_cast<float>(m % 6);
  const vismo::FieldView<float> field(values.data(), {6, 6, 6});
  vismo::Scene scene;
  scene.isosurfaces.push_back({2.5});
  scene.width = 64;
  scene.height = 48;
  scene.camera = vismo::Camera::perspective({2.5, 2.5, 40}, {2.5, 2.5, 2.5}, {0, 1, 0}, 30);
  std::vector<std::uintmax_t> sizes;
  std::vector<std::vector<std::uint8_t>> pixels;
  for (const int level : {0, 9}) {
    scene.output = path("options" + std::to_string(level) + ".png");
    scene.output_options.png_compression = level;
    vismo::render_blocks({vismo::AnyField{field}}, scene);
    sizes.push_back(std::filesystem::file_size(scene.output));
    pixels.emplace_back();
    read_back(scene.output, OIIO::TypeDesc::UINT8, pixels.back());
  }
  EXPECT_GE(sizes[0], static_cast<std::uintmax_t>(3 * 64 * 48));
  EXPECT_LT(sizes[1] * 4, sizes[0]);
  EXPECT_EQ(pixels[0], pixels[1]);
}

TEST_F(ImageIo, UnknownExtensionThrowsIoErrorNamingThePath) {
  std::vector<std::uint8_t> unused;
  const vismo::Image image = make_test_image(unused);
  for (const std::string name : {"image.not-a-format", "no_extension"}) {
    const std::string file = path(name);
    try {
      vismo::write_image(image, file);
      ADD_FAILURE() << "no exception for " << file;
    } catch (const vismo::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(file));
  }
}

TEST_F(ImageIo, UnwritableDirectoryThrowsIoErrorNamingThePath) {
  // Root may write anywhere, so use paths whose directory cannot exist: a missing one, and one below a
  // regular file.
  std::vector<std::uint8_t> unused;
  const vismo::Image image = make_test_image(unused);
  std::ofstream(path("plain-file")) << "x";
  for (const std::string& file :
       {path("missing/dir/out.png"), path("plain-file/out.png"), path("missing/out.exr")}) {
    try {
      vismo::write_image(image, file);
      ADD_FAILURE() << "no exception for " << file;
    } catch (const vismo::IoError& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    }
  }
}

TEST_F(ImageIo, EmptyImageThrowsInvalidArgument) {
  EXPECT_THROW(vismo::write_image(vismo::Image{}, path("empty.png")), vismo::InvalidArgument);
  EXPECT_FALSE(fs::exists(path("empty.png")));
}

}  // namespace
