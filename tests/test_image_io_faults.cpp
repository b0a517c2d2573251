// write_image under faults: a disk that is full, a file-size limit and a writer killed mid-image.
// Each failure raises IoError naming the path, and the final name only ever holds a complete image:
// the previous one or the new one, never a part of either.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "scratch_directory.hpp"
#include "vismo/vismo.hpp"

namespace {

namespace fs = std::filesystem;

using ImageIoFaults = vismo_test::ScratchDirectory;

// Noise (so PNG cannot compress it away) in which every pixel's red byte is `tag`: the image a
// reader finds tells which write it came from.
vismo::Image tagged_noise(int width, int height, std::uint8_t tag) {
  vismo::Image image(width, height);
  std::mt19937 rng(tag);
  std::uniform_int_distribution<int> byte(0, 255);
  for (std::size_t p = 0; p < image.pixel_count(); ++p) {
    image.rgba()[4 * p + 0] = static_cast<float>(tag) / 255.0f;
    for (int c = 1; c < 3; ++c) image.rgba()[4 * p + c] = static_cast<float>(byte(rng)) / 255.0f;
    image.rgba()[4 * p + 3] = 1.0f;
  }
  return image;
}

// The red byte every pixel of the PNG at `file` holds, or -1 if the file cannot be read whole or its
// pixels disagree (a torn or mixed file).
int tag_of(const std::string& file, int width, int height) {
  auto in = OIIO::ImageInput::open(file);
  if (!in) return -1;
  const OIIO::ImageSpec spec = in->spec();
  if (spec.width != width || spec.height != height || spec.nchannels != 3) return -1;
  std::vector<std::uint8_t> px(static_cast<std::size_t>(width) * height * 3);
  if (!in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data())) return -1;
  for (std::size_t p = 0; p < px.size(); p += 3)
    if (px[p] != px[0]) return -1;
  return px[0];
}

void expect_io_error_naming(const std::string& file, const vismo::Image& image) {
  try {
    vismo::write_image(image, file);
    ADD_FAILURE() << "write_image('" << file << "') returned normally";
  } catch (const vismo::IoError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

TEST_F(ImageIoFaults, FullDiskRaisesIoErrorNamingThePath) {
  // /dev/full takes no byte (ENOSPC); a link to it is the target, so it is written in place.
  const std::string file = path("full.png");
  fs::create_symlink("/dev/full", file);
  expect_io_error_naming(file, tagged_noise(64, 32, 1));
  EXPECT_TRUE(fs::is_symlink(file)) << "the device link was replaced";
}

TEST_F(ImageIoFaults, FileSizeLimitRaisesIoErrorAndKeepsThePreviousImage) {
  const std::string file = path("limited.png");
  const int w = 128, h = 64;  // about 25 kB of noise against a limit of 4 kB
  vismo::write_image(tagged_noise(w, h, 7), file);
  // The limit applies to this process only (each test runs in its own); SIGXFSZ ignored turns the
  // signal into write() failing with EFBIG, as a simulation that limits its files would have it.
  rlimit saved{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  rlimit limited = saved;
  limited.rlim_cur = 4096;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limited), 0);
  expect_io_error_naming(file, tagged_noise(w, h, 9));
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &saved), 0);
  ::signal(SIGXFSZ, old_handler);
  EXPECT_EQ(tag_of(file, w, h), 7) << "the previous complete image is gone";
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string(), file) << "a temporary file was left behind";
}

TEST_F(ImageIoFaults, WriterKilledMidImageNeverLeavesATornFile) {
  // 1024x512 noise at zlib level 0: 1.5 MB per file, milliseconds a write, in a loop alternating two
  // images, killed at random moments once the first image is there. The parent makes the images and
  // loads the writer before fork() so the child starts writing at once.
  const std::string file = path("frame.png");
  const int w = 1024, h = 512;
  const vismo::Image a = tagged_noise(w, h, 11), b = tagged_noise(w, h, 22);
  vismo::load_image_writer();
  std::mt19937 rng(2024);
  std::uniform_int_distribution<int> delay_us(0, 50000);
  for (int round = 0; round < 12; ++round) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      vismo::ImageWriteOptions options;
      options.png_compression = 0;
      for (int i = 0;; ++i) vismo::write_image(i % 2 == 0 ? a : b, file, options);
    }
    // Until the first image is complete (later rounds find the previous one at once).
    while (!fs::exists(file) && ::waitpid(child, nullptr, WNOHANG) == 0)
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ::kill(child, SIGKILL);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the writer stopped before it was killed";
    ASSERT_TRUE(fs::exists(file));
    const int tag = tag_of(file, w, h);
    EXPECT_TRUE(tag == 11 || tag == 22) << "round " << round << ": '" << file << "' is torn ("
                                        << fs::file_size(file) << " bytes)";
  }
}

}  // namespace
