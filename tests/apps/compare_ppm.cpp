// Compares two binary PPM (P6, 8-bit) images of the same scene, as the
// synthetic_spheres layout test writes them: a pixel counts as covered when
// it is not the black background (every shaded sphere pixel has ambient
// light, so it is never black). Prints the counts; exits 1 when coverage
// differs anywhere, or more than MAX_PIXELS pixels differ, or any channel by
// more than MAX_LEVELS.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace {

struct Ppm {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

Ppm read_ppm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int maxval = 0;
  Ppm p;
  if (!(in >> magic >> p.width >> p.height >> maxval) || magic != "P6" || maxval != 255) {
    std::cerr << "compare_ppm: " << path << " is not an 8-bit binary PPM\n";
    std::exit(2);
  }
  in.get();  // the one whitespace byte before the pixels
  p.rgb.resize(static_cast<std::size_t>(p.width) * p.height * 3);
  if (!in.read(reinterpret_cast<char*>(p.rgb.data()), static_cast<std::streamsize>(p.rgb.size()))) {
    std::cerr << "compare_ppm: " << path << " is truncated\n";
    std::exit(2);
  }
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: compare_ppm A.ppm B.ppm MAX_PIXELS MAX_LEVELS\n";
    return 2;
  }
  const Ppm a = read_ppm(argv[1]), b = read_ppm(argv[2]);
  const long max_pixels = std::atol(argv[3]);
  const int max_levels = std::atoi(argv[4]);
  if (a.width != b.width || a.height != b.height) {
    std::cerr << "compare_ppm: sizes differ\n";
    return 1;
  }
  long covered = 0, coverage = 0, differing = 0;
  int largest = 0;
  for (std::size_t px = 0; px < a.rgb.size(); px += 3) {
    const bool ca = a.rgb[px] | a.rgb[px + 1] | a.rgb[px + 2], cb = b.rgb[px] | b.rgb[px + 1] | b.rgb[px + 2];
    covered += ca;
    coverage += ca != cb;
    int d = 0;
    for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(int(a.rgb[px + c]) - int(b.rgb[px + c])));
    differing += d > 0;
    largest = std::max(largest, d);
  }
  std::cout << "covered " << covered << " coverage_differs " << coverage << " pixels_differ " << differing
            << " max_levels " << largest << "\n";
  if (covered == 0) {
    std::cerr << "compare_ppm: nothing covered (an empty scene compares equal to anything)\n";
    return 1;
  }
  return coverage == 0 && differing <= max_pixels && largest <= max_levels ? 0 : 1;
}
