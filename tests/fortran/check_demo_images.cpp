// Renders the fields apps/fortran_demo wrote at its dump step again through
// the C++ API in one process (vismo::Renderer, the demo's YAML) and compares
// every image of that step with the demo's, pixel by pixel.
//
//   check_demo_images CONFIG DEMO_DIR MODE [SCENE:MAX_PIXELS:MAX_LEVELS ...]
//
// MODE `blocks` registers every rank's block as the demo registered it (its
// owned nodes, ghost layer and placement); `assembled` registers the global
// grid as one periodic block. A scene without a tolerance must match
// exactly. Exits 1 when an image differs beyond its scene's tolerance,
// covers other pixels than the demo's, or shows nothing but background; 2
// on bad input.
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "demo_field_dump.hpp"
#include "vismo/renderer.hpp"

namespace {

namespace fs = std::filesystem;
using vismo_test::DumpedBlock;

struct Tolerance {
  long pixels = 0;
  int levels = 0;
};

std::vector<DumpedBlock> read_dumps(const fs::path& dir) {
  std::vector<fs::path> paths;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("fortran_demo_fields_", 0) == 0 && e.path().extension() == ".bin") paths.push_back(e.path());
  }
  std::sort(paths.begin(), paths.end());
  if (paths.empty()) throw std::runtime_error(dir.string() + ": no fortran_demo_fields_*.bin");
  std::vector<DumpedBlock> blocks;
  for (const fs::path& p : paths) blocks.push_back(vismo_test::read_dumped_block(p.string()));
  return blocks;
}

// A block's field as the demo registered it through the Fortran module.
vismo::AnyField view_of_block(const DumpedBlock& b, const std::string& name) {
  vismo::FieldLayout layout;
  vismo::GhostWidths ghosts;
  vismo::GridPlacement placement;
  for (int a = 0; a < 3; ++a) {
    ghosts.lo[a] = b.ghost_low[a];
    ghosts.hi[a] = b.ghost_high[a];
    placement.periodic[a] = b.periodic[a] != 0;
  }
  const auto alloc = b.allocated();
  layout.ghosts = ghosts;
  layout.allocated = {alloc[0], alloc[1], alloc[2]};
  placement.offset = {b.global_offset[0], b.global_offset[1], b.global_offset[2]};
  placement.global = {b.global_dims[0], b.global_dims[1], b.global_dims[2]};
  placement.ownership = vismo::Ownership::disjoint;
  layout.placement = placement;
  return vismo::FieldView<double>(b.field(name).values.data(), {b.owned[0], b.owned[1], b.owned[2]},
                                  {b.origin[0], b.origin[1], b.origin[2]}, {b.spacing[0], b.spacing[1], b.spacing[2]},
                                  layout, name);
}

// The global grid of every field as one block, with one ghost layer on
// every side holding the periodic wrap (global node -1 is node N-1, node N
// is node 0): what a one-process run of the simulation would register.
DumpedBlock assemble(const std::vector<DumpedBlock>& blocks) {
  const DumpedBlock& first = blocks.front();
  DumpedBlock whole = first;
  whole.global_offset = {0, 0, 0};
  whole.owned = first.global_dims;
  whole.ghost_low = whole.ghost_high = {1, 1, 1};
  whole.origin = {0, 0, 0};
  const auto alloc = whole.allocated();
  const std::array<std::int64_t, 3> n{first.global_dims[0], first.global_dims[1], first.global_dims[2]};
  for (std::size_t f = 0; f < whole.fields.size(); ++f) {
    std::vector<double>& out = whole.fields[f].values;
    out.assign(static_cast<std::size_t>(alloc[0] * alloc[1] * alloc[2]), 0.0);
    for (const DumpedBlock& b : blocks) {
      const std::vector<double>& in = b.fields[f].values;
      const auto ba = b.allocated();
      for (std::int64_t k = 0; k < b.owned[2]; ++k)
        for (std::int64_t j = 0; j < b.owned[1]; ++j)
          for (std::int64_t i = 0; i < b.owned[0]; ++i) {
            const std::int64_t g[3] = {b.global_offset[0] + i, b.global_offset[1] + j, b.global_offset[2] + k};
            const double v = in[static_cast<std::size_t>((i + b.ghost_low[0]) +
                                                         ba[0] * ((j + b.ghost_low[1]) + ba[1] * (k + b.ghost_low[2])))];
            // Node g, and its wrap copies in the ghost layer (-1 and N).
            for (std::int64_t dz : {0, 1, -1})
              for (std::int64_t dy : {0, 1, -1})
                for (std::int64_t dx : {0, 1, -1}) {
                  const std::int64_t x = g[0] + dx * n[0], y = g[1] + dy * n[1], z = g[2] + dz * n[2];
                  if (x < -1 || x > n[0] || y < -1 || y > n[1] || z < -1 || z > n[2]) continue;
                  out[static_cast<std::size_t>((x + 1) + alloc[0] * ((y + 1) + alloc[1] * (z + 1)))] = v;
                }
          }
    }
  }
  return whole;
}

struct Pixels {
  int width = 0, height = 0, channels = 0;
  std::vector<unsigned char> values;
};

Pixels read_png(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error(path.string() + ": cannot be read: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  Pixels p{spec.width, spec.height, spec.nchannels, {}};
  p.values.resize(static_cast<std::size_t>(p.width) * p.height * p.channels);
  if (!in->read_image(0, 0, 0, p.channels, OIIO::TypeDesc::UINT8, p.values.data()))
    throw std::runtime_error(path.string() + ": " + in->geterror());
  return p;
}

// Compares one image pair; prints the counts and returns whether it passes.
bool images_agree(const fs::path& demo, const fs::path& reference, Tolerance tolerance) {
  const Pixels a = read_png(demo), b = read_png(reference);
  if (a.width != b.width || a.height != b.height || a.channels != b.channels) {
    std::cout << demo.filename().string() << ": sizes differ\n";
    return false;
  }
  // A pixel not black (the scenes' background) shows something; a seam
  // (a cell drawn by no block) shows as pixels covered in one image only.
  long differing = 0, covered = 0, coverage_differs = 0;
  int largest = 0;
  const std::size_t c = static_cast<std::size_t>(a.channels);
  for (std::size_t px = 0; px < a.values.size(); px += c) {
    int d = 0;
    bool lit_a = false, lit_b = false;
    for (std::size_t ch = 0; ch < c; ++ch) {
      d = std::max(d, std::abs(int{a.values[px + ch]} - int{b.values[px + ch]}));
      lit_a = lit_a || a.values[px + ch] != 0;
      lit_b = lit_b || b.values[px + ch] != 0;
    }
    differing += d > 0;
    covered += lit_b;
    coverage_differs += lit_a != lit_b;
    largest = std::max(largest, d);
  }
  const bool ok =
      covered > 0 && coverage_differs == 0 && differing <= tolerance.pixels && largest <= tolerance.levels;
  std::cout << demo.filename().string() << ": " << a.width * a.height << " pixels, " << covered
            << " not background, coverage differs in " << coverage_differs << ", " << differing
            << " differ, by up to " << largest << "/255 (allowed " << tolerance.pixels << " pixels, "
            << tolerance.levels << "/255)" << (ok ? "" : "  FAILED")
            << (covered == 0 ? " (nothing but background)" : "") << "\n";
  return ok;
}

std::map<std::string, Tolerance> parse_tolerances(int argc, char** argv, int first) {
  std::map<std::string, Tolerance> tolerances;
  for (int i = first; i < argc; ++i) {
    const std::string spec = argv[i];
    const std::size_t a = spec.find(':'), b = spec.rfind(':');
    if (a == std::string::npos || a == b) throw std::runtime_error("bad tolerance '" + spec + "'");
    tolerances[spec.substr(0, a)] = {std::atol(spec.substr(a + 1, b - a - 1).c_str()),
                                     std::atoi(spec.substr(b + 1).c_str())};
  }
  return tolerances;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4 || (std::string(argv[3]) != "blocks" && std::string(argv[3]) != "assembled")) {
    std::cerr << "usage: check_demo_images CONFIG DEMO_DIR blocks|assembled [SCENE:MAX_PIXELS:MAX_LEVELS ...]\n";
    return 2;
  }
  try {
    const fs::path config = fs::absolute(argv[1]), demo_dir = fs::absolute(argv[2]);
    const std::string mode = argv[3];
    const std::map<std::string, Tolerance> tolerances = parse_tolerances(argc, argv, 4);
    std::vector<DumpedBlock> blocks = read_dumps(demo_dir);
    if (mode == "assembled") blocks = {assemble(blocks)};

    // The configuration's output folder is relative: its images land here.
    const fs::path reference_dir = demo_dir / ("reference_" + mode);
    fs::remove_all(reference_dir);
    fs::create_directories(reference_dir);
    fs::current_path(reference_dir);
    vismo::Renderer renderer(vismo::ConfigSource::file(config.string()));
    for (const vismo_test::DumpedField& field : blocks.front().fields) {
      std::vector<vismo::AnyField> views;
      for (const DumpedBlock& b : blocks) views.push_back(view_of_block(b, field.name));
      renderer.add_field(field.name, views);
    }
    const vismo::PublishReport report = renderer.publish(blocks.front().step, blocks.front().time);
    renderer.close();
    if (report.images.empty()) throw std::runtime_error("no scene is due at the dump step");

    bool all_agree = true;
    for (const vismo::PublishedImage& image : report.images) {
      const auto t = tolerances.find(image.scene);
      all_agree &= images_agree(demo_dir / image.path, reference_dir / image.path,
                                t == tolerances.end() ? Tolerance{} : t->second);
    }
    std::cout << report.images.size() << " images of step " << blocks.front().step << " from " << mode << ": "
              << (all_agree ? "agree" : "DIFFER") << "\n";
    return all_agree ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "check_demo_images: " << e.what() << "\n";
    return 2;
  }
}
