// Checks on the 8-bit images apps/insitu_demo writes, read through
// OpenImageIO. The background is taken to be an image's most frequent
// colour; "covered" pixels are the others.
//
//   compare_png content MIN_COVERED_FRACTION MIN_COLOURS A...
//       each A shows something: enough covered pixels and distinct colours.
//   compare_png changed MIN_DIFFERING_FRACTION A B [A B ...]
//       B differs from A in at least that fraction of A's covered pixels.
//   compare_png agree MAX_DIFFERING_FRACTION MAX_LEVELS MAX_COVERAGE_FRACTION A B [A B ...]
//       A and B (one scene, two decompositions) differ in at most that
//       fraction of A's covered pixels, by at most MAX_LEVELS in any
//       channel, and the pixels covered in one and background in the other
//       are at most MAX_COVERAGE_FRACTION of A's covered pixels.
// Prints what it measured per image; exits 0 when the check holds for
// every one, 1 when not, 2 on a usage or read error.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {

struct Rgb8 {
  int width = 0, height = 0;
  std::vector<std::uint32_t> pixels;  // 0xRRGGBB
};

Rgb8 read_rgb8(const std::string& path) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) {
    std::fprintf(stderr, "compare_png: cannot open %s: %s\n", path.c_str(), OIIO::geterror().c_str());
    std::exit(2);
  }
  const OIIO::ImageSpec& spec = in->spec();
  std::vector<unsigned char> rgb(static_cast<std::size_t>(spec.width) * spec.height * 3);
  if (spec.nchannels < 3 || !in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, rgb.data())) {
    std::fprintf(stderr, "compare_png: cannot read RGB from %s\n", path.c_str());
    std::exit(2);
  }
  Rgb8 image{spec.width, spec.height, {}};
  for (std::size_t p = 0; p < rgb.size(); p += 3)
    image.pixels.push_back(std::uint32_t{rgb[p]} << 16 | std::uint32_t{rgb[p + 1]} << 8 | rgb[p + 2]);
  return image;
}

std::uint32_t most_frequent(const Rgb8& image, std::size_t* distinct) {
  std::map<std::uint32_t, std::size_t> counts;
  for (std::uint32_t c : image.pixels) ++counts[c];
  *distinct = counts.size();
  return std::max_element(counts.begin(), counts.end(), [](auto& a, auto& b) { return a.second < b.second; })->first;
}

int channel_difference(std::uint32_t a, std::uint32_t b) {
  int d = 0;
  for (int shift : {0, 8, 16}) d = std::max(d, std::abs(int(a >> shift & 255) - int(b >> shift & 255)));
  return d;
}

struct Difference {
  std::size_t covered = 0, differing = 0, coverage_differs = 0;
  int max_levels = 0;
  double fraction() const { return of_covered(differing); }
  double of_covered(std::size_t count) const {
    return covered ? static_cast<double>(count) / static_cast<double>(covered) : 1.0;
  }
};

Difference difference(const Rgb8& a, const Rgb8& b) {
  if (a.width != b.width || a.height != b.height) {
    std::fprintf(stderr, "compare_png: the images differ in size\n");
    std::exit(1);
  }
  std::size_t distinct = 0;
  const std::uint32_t background = most_frequent(a, &distinct);
  Difference d;
  for (std::size_t p = 0; p < a.pixels.size(); ++p) {
    const bool covered_a = a.pixels[p] != background, covered_b = b.pixels[p] != background;
    d.covered += covered_a;
    d.coverage_differs += covered_a != covered_b;
    const int levels = channel_difference(a.pixels[p], b.pixels[p]);
    d.differing += levels > 0;
    d.max_levels = std::max(d.max_levels, levels);
  }
  return d;
}

void print(const std::string& a, const std::string& b, const Difference& d, bool holds) {
  std::printf("%s vs %s: %zu covered, %zu differ (%.4f of covered), up to %d/255, coverage differs at %zu (%.4f)%s\n",
              a.c_str(), b.c_str(), d.covered, d.differing, d.fraction(), d.max_levels, d.coverage_differs,
              d.of_covered(d.coverage_differs), holds ? "" : "  FAILS");
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  const std::vector<std::string> args(argv + std::min(argc, 2), argv + argc);
  // Each check over every file (content) or pair of files (changed, agree)
  // after its thresholds: one process, since loading OpenImageIO takes most
  // of a second.
  bool ok = true;
  if (mode == "content" && args.size() >= 3) {
    for (std::size_t f = 2; f < args.size(); ++f) {
      const Rgb8 a = read_rgb8(args[f]);
      std::size_t distinct = 0;
      const std::uint32_t background = most_frequent(a, &distinct);
      const auto covered = static_cast<std::size_t>(
          std::count_if(a.pixels.begin(), a.pixels.end(), [&](std::uint32_t c) { return c != background; }));
      const double fraction = static_cast<double>(covered) / static_cast<double>(a.pixels.size());
      const bool holds = fraction >= std::atof(args[0].c_str()) &&
                         distinct >= static_cast<std::size_t>(std::atol(args[1].c_str()));
      std::printf("%s: %.3f covered, %zu colours%s\n", args[f].c_str(), fraction, distinct, holds ? "" : "  FAILS");
      ok = ok && holds;
    }
    return ok ? 0 : 1;
  }
  if (mode == "changed" && args.size() >= 3 && args.size() % 2 == 1) {
    for (std::size_t f = 1; f < args.size(); f += 2) {
      const Difference d = difference(read_rgb8(args[f]), read_rgb8(args[f + 1]));
      const bool holds = d.covered > 0 && d.fraction() >= std::atof(args[0].c_str());
      print(args[f], args[f + 1], d, holds);
      ok = ok && holds;
    }
    return ok ? 0 : 1;
  }
  if (mode == "agree" && args.size() >= 5 && args.size() % 2 == 1) {
    for (std::size_t f = 3; f < args.size(); f += 2) {
      const Difference d = difference(read_rgb8(args[f]), read_rgb8(args[f + 1]));
      const bool holds = d.covered > 0 && d.fraction() <= std::atof(args[0].c_str()) &&
                         d.max_levels <= std::atoi(args[1].c_str()) &&
                         d.of_covered(d.coverage_differs) <= std::atof(args[2].c_str());
      print(args[f], args[f + 1], d, holds);
      ok = ok && holds;
    }
    return ok ? 0 : 1;
  }
  std::fprintf(stderr,
               "usage: compare_png content MIN_COVERED_FRACTION MIN_COLOURS A...\n"
               "       compare_png changed MIN_DIFFERING_FRACTION A B [A B ...]\n"
               "       compare_png agree MAX_DIFFERING_FRACTION MAX_LEVELS MAX_COVERAGE_FRACTION A B [A B ...]\n");
  return 2;
}
