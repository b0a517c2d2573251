// One in-situ step against the same images rendered by standalone calls:
// the spheres (P subdomains of n^3 nodes in one process) registered with a
// vismo::Renderer made from CONFIG; each round publishes one step (timed:
// publish's blocking time; then close() waits for the writers, untimed),
// then renders every scene and view of CONFIG through render_blocks() with
// scene.output set, as a code without the Renderer would (timed: the calls,
// writing included). Rounds alternate, so both see the same machine load.
// Prints each round and the medians; the ratio is publish's blocking time
// over the standalone calls' time for the same images.
//
//   publish_against_render CONFIG [--n 240] [--P 2] [--rounds 3] [--out DIR]
// (DIR: the standalone images, default publish_against_render_out/standalone;
// benchmarks/paper_three_scenes_two_isosurfaces.yaml, the paper's step, and
// benchmarks/three_scenes_six_views.yaml are the steps docs/performance.md measures.)
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"  // src/insitu: the scenes and views the Renderer makes of CONFIG
#include "spheres.hpp"
#include "views.hpp"
#include "vismo/image_io.hpp"
#include "vismo/renderer.hpp"
#include "vismo/vismo.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

struct Settings {
  std::string config;
  std::string out = "publish_against_render_out/standalone";
  int n = 240, P = 2, rounds = 3;
};

Settings parse(int argc, char** argv) {
  Settings s;
  for (int a = 1; a < argc; ++a) {
    const std::string flag = argv[a];
    if (flag.rfind("--", 0) != 0) {
      s.config = flag;
    } else if (a + 1 < argc && flag == "--n") {
      s.n = std::atoi(argv[++a]);
    } else if (a + 1 < argc && flag == "--P") {
      s.P = std::atoi(argv[++a]);
    } else if (a + 1 < argc && flag == "--rounds") {
      s.rounds = std::atoi(argv[++a]);
    } else if (a + 1 < argc && flag == "--out") {
      s.out = argv[++a];
    } else {
      throw vismo::InvalidArgument("unknown flag or missing value: " + flag);
    }
  }
  if (s.config.empty() || s.n < 2 || s.P < 1 || s.rounds < 1)
    throw vismo::InvalidArgument("usage: publish_against_render CONFIG [--n 240] [--P 2] [--rounds 3] [--out DIR]");
  return s;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Stage seconds summed over a step's images.
struct StageSums {
  double total = 0, survey = 0, queue = 0, casting = 0, compaction = 0, compositing = 0, slices = 0, output = 0;
  void add(const vismo::RenderStats& s) {
    total += s.total;
    survey += s.stages.block_survey;
    queue += s.stages.ray_queue;
    casting += s.stages.ray_casting;
    compaction += s.stages.compaction;
    compositing += s.stages.compositing;
    slices += s.stages.slices;
    output += s.stages.output;
  }
  void print(const char* what) const {
    std::printf("  %-10s images %.3f s: survey %.3f, ray queue %.3f, casting %.3f, compaction %.3f, "
                "compositing %.3f, slices %.3f, output %.3f\n",
                what, total, survey, queue, casting, compaction, compositing, slices, output);
  }
};

// Every scene and view of the configuration, through render_blocks(), each
// image written to its file before the next starts.
StageSums render_standalone(const vismo::detail::RendererConfig& config, const std::vector<vismo::FieldSet>& sets,
                            const vismo::Box3& domain, const std::string& folder, int round,
                            std::map<std::string, double>& per_scene) {
  StageSums sums;
  for (const vismo::detail::SceneConfig& sc : config.scenes)
    for (const vismo::detail::ViewSpec& view : sc.views) {
      vismo::Scene scene = sc.scene;
      scene.camera = vismo::detail::view_camera(view, domain);
      scene.output = folder + "/" + config.output.name.expand(sc.name, view.name, round, round) + "." +
                     config.output.format;
      scene.output_options = config.output.write_options;
      const vismo::RenderStats stats = vismo::render_blocks(sets, scene).stats;
      sums.add(stats);
      per_scene[sc.name] += stats.total;
    }
  return sums;
}

void print_per_scene(const char* what, const std::map<std::string, double>& per_scene) {
  std::printf("  %-10s per scene:", what);
  for (const auto& [name, seconds] : per_scene) std::printf(" %s %.3f s", name.c_str(), seconds);
  std::printf("\n");
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

}  // namespace

int main(int argc, char** argv) try {
  const Settings settings = parse(argc, argv);
  vismo::load_image_writer();
  vismo::spheres::Params params = vismo::spheres::with_size(settings.n, 1, 1.0);
  params.P = settings.P;
  const std::vector<float> values = vismo::spheres::make_subdomain(params);
  std::vector<vismo::AnyField> blocks = vismo::spheres::subdomain_views(values, params);
  std::vector<vismo::FieldSet> sets;
  vismo::Box3 domain = vismo::field_bounds(blocks.front());
  for (vismo::AnyField& b : blocks) {
    b = std::visit([](const auto& v) { return vismo::AnyField{v.renamed("distance")}; }, b);
    sets.push_back({b});
    const vismo::Box3 box = vismo::field_bounds(b);
    domain = {{std::min(domain.lo.x, box.lo.x), std::min(domain.lo.y, box.lo.y), std::min(domain.lo.z, box.lo.z)},
              {std::max(domain.hi.x, box.hi.x), std::max(domain.hi.y, box.hi.y), std::max(domain.hi.z, box.hi.z)}};
  }
  const vismo::detail::RendererConfig config = vismo::detail::parse_config(read_text(settings.config), settings.config);
  std::filesystem::create_directories(settings.out);

  vismo::Renderer renderer(vismo::ConfigSource::file(settings.config));
  renderer.add_field("distance", blocks);
  // Round 0 warms both (block cache, writer thread, page faults) untimed.
  std::vector<double> publish_s, standalone_s, written_s;
  for (int round = 0; round <= settings.rounds; ++round) {
    const vismo::PublishReport report = renderer.publish(round, round);
    const Clock::time_point close_start = Clock::now();
    renderer.close();
    const double close_s = seconds_since(close_start);
    StageSums published;
    std::map<std::string, double> published_per_scene, standalone_per_scene;
    for (const vismo::PublishedImage& image : report.images) {
      published.add(image.stats);
      published_per_scene[image.scene] += image.stats.total;
    }
    const Clock::time_point start = Clock::now();
    const StageSums standalone = render_standalone(config, sets, domain, settings.out, round, standalone_per_scene);
    const double standalone_wall = seconds_since(start);
    std::printf("round %d: publish %zu images, blocked %.3f s (+ %.3f s until written); standalone %.3f s, "
                "ratio %.2f\n",
                round, report.images.size(), report.blocking_seconds, close_s, standalone_wall,
                report.blocking_seconds / standalone_wall);
    published.print("publish");
    standalone.print("standalone");
    print_per_scene("publish", published_per_scene);
    print_per_scene("standalone", standalone_per_scene);
    if (round == 0) continue;
    publish_s.push_back(report.blocking_seconds);
    written_s.push_back(report.blocking_seconds + close_s);
    standalone_s.push_back(standalone_wall);
  }
  const double p = median(publish_s), w = median(written_s), s = median(standalone_s);
  std::printf("medians of %d rounds: publish blocked %.3f s, until written %.3f s, standalone %.3f s; "
              "per-image ratio %.2f (until written %.2f)\n",
              settings.rounds, p, w, s, p / s, w / s);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "publish_against_render: %s\n", e.what());
  return 1;
}
