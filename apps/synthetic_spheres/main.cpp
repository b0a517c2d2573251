// synthetic_spheres: renders the paper's sphere scenes (section 3) and
// reports per-stage times, the average live lanes and, on request, the
// errors against the analytic spheres. Flags and --json keys are a contract.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "distributed.hpp"
#include "slice_flags.hpp"
#include "spheres.hpp"
#include "sweep.hpp"
#include "table1.hpp"
#include "vismo/vismo.hpp"

namespace {

constexpr const char* kHelp = R"(synthetic_spheres: render the VISMO paper's synthetic sphere scenes.

Dataset (../shared/specs/synthetic-spheres.md):
  --P N           subdomains along x, one block each (default 2; under mpirun
                  with more than one rank: the rank count, one subdomain per rank)
  --n N           grid points per axis per subdomain (default 240)
  --K N           spheres per axis per subdomain: 1, 2, 3, 4 give the paper's
                  2, 16, 54, 128 spheres for P = 2 (default 1)
  --s X           radius factor, radius = s * 0.4 / K (default 1; paper: 1, 0.5, 0.25)
  --level X       isosurface level (default 1.0, the sphere surfaces)

View:
  --view NAME     front | oblique | inside (default front)
  --eye x,y,z     custom camera position (with --target; overrides --view)
  --target x,y,z  custom camera target
  --fov DEG       vertical field of view for a custom camera (default 30)
  --width N       image width in pixels (default 2048)
  --height N      image height in pixels (default 1024)

Rendering:
  --backend NAME  auto | scalar | highway | ve (default auto: the build's default)
  --threads N     worker threads, 0 = every core this process may use (default 0)
  --batch N       rays per batch: 1, 3, 16, 64, 255, 256, 1024 (default 256)
  --step X        sampling step in voxels (default 1)
  --refine N      hit refinement iterations (default 3)
  --block N       block-skipping macro cell edge in cells, 0 = no skipping (default 8)
  --refinement M  hit refinement: linear | illinois | bisection | exact (default
                  illinois; exact solves the interpolant's cubic per cell, ignoring --step)
  --normals M     central | forward | none (default central)
  --composite S   auto | binary-swap | radix-k | direct-send: how ranks composite (default auto)

%SLICES%
Output and reporting:
  --out FILE      write the image (PNG, or any format OpenImageIO writes, by extension)
  --repeat N      render N times after one warm-up render; report the median (default 1)
  --accuracy      measure coverage, depth, normal and PSNR errors against the analytic spheres;
                  with --slice (and no --level): colour errors against the colormap
                  of the analytic field
  --sweep         render over a grid of step, refinement, normals and block size
                  settings (one varied at a time around the given ones) and print
                  time and accuracy per setting as a Markdown table, with the
                  Pareto front; --repeat sets renders per setting (default 1)
  --json          print one JSON object on stdout instead of the table
  --table1        the paper's Table 1 (K = 1..4 x s = 1, 1/2, 1/4), stage breakdown,
                  section 3.3 cases and compositing per strategy (median of --repeat, default 3)
  --composite-table  only the compositing-per-strategy part of --table1
  --help          this text
)";

struct Options {
  vismo::spheres::Params data;
  double level = 1.0;
  bool level_given = false;
  std::vector<std::pair<std::string, std::string>> slice_flags;  // parsed once --P is known
  vismo::spheres::SliceFlags slice;
  std::string view = "front";
  std::optional<vismo::Vec3d> eye, target;
  double fov = 30.0;
  int width = 2048, height = 1024;
  vismo::RenderOptions render;
  std::string out;
  int repeat = 1;
  bool accuracy = false;
  bool json = false;
  bool sweep = false;
  std::string composite = "auto";
  bool table1 = false, composite_table = false;
  bool P_given = false;
  std::string composite_used = "none";  // what ran: "none" for one process
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <class T>
T parse_number(std::string_view flag, std::string_view text) {
  T value{};
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end)
    throw UsageError(std::string(flag) + ": '" + std::string(text) + "' is not a valid number");
  return value;
}

vismo::Vec3d parse_vec3(std::string_view flag, std::string_view text) {
  double v[3];
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = text.find(',');
    if ((i < 2) != (comma != std::string_view::npos))
      throw UsageError(std::string(flag) + ": expected x,y,z, got '" + std::string(text) + "'");
    v[i] = parse_number<double>(flag, text.substr(0, comma));
    text = comma == std::string_view::npos ? std::string_view{} : text.substr(comma + 1);
  }
  return {v[0], v[1], v[2]};
}

vismo::HitRefinement parse_refinement(std::string_view v) {
  if (v == "linear") return vismo::HitRefinement::linear;
  if (v == "illinois") return vismo::HitRefinement::illinois;
  if (v == "bisection") return vismo::HitRefinement::bisection;
  if (v == "exact") return vismo::HitRefinement::exact;
  throw UsageError("--refinement: expected linear, illinois, bisection or exact, got '" + std::string(v) + "'");
}

vismo::NormalMode parse_normals(std::string_view v) {
  if (v == "central") return vismo::NormalMode::central;
  if (v == "forward") return vismo::NormalMode::forward;
  if (v == "none") return vismo::NormalMode::none;
  throw UsageError("--normals: expected central, forward or none, got '" + std::string(v) + "'");
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::string help = kHelp;
      help.replace(help.find("%SLICES%"), 8, vismo::spheres::kSliceFlagsHelp);
      std::cout << help;
      std::exit(0);
    }
    if (flag == "--json") { o.json = true; continue; }
    if (flag == "--accuracy") { o.accuracy = true; continue; }
    if (flag == "--sweep") { o.sweep = true; continue; }
    if (flag == "--table1") { o.table1 = true; continue; }
    if (flag == "--composite-table") { o.composite_table = true; continue; }
    if (i + 1 >= argc) throw UsageError(std::string(flag) + ": missing value (or unknown flag)");
    const std::string_view value = argv[++i];
    if (flag == "--P") { o.data.P = parse_number<int>(flag, value); o.P_given = true; }
    else if (flag == "--n") o.data.n = parse_number<int>(flag, value);
    else if (flag == "--K") o.data.K = parse_number<int>(flag, value);
    else if (flag == "--s") o.data.s = parse_number<double>(flag, value);
    else if (flag == "--level") { o.level = parse_number<double>(flag, value); o.level_given = true; }
    else if (flag == "--slice" || flag == "--slice-plane" || flag == "--colormap" || flag == "--range")
      o.slice_flags.emplace_back(flag, value);
    else if (flag == "--view") o.view = value;
    else if (flag == "--eye") o.eye = parse_vec3(flag, value);
    else if (flag == "--target") o.target = parse_vec3(flag, value);
    else if (flag == "--fov") o.fov = parse_number<double>(flag, value);
    else if (flag == "--width") o.width = parse_number<int>(flag, value);
    else if (flag == "--height") o.height = parse_number<int>(flag, value);
    else if (flag == "--backend") o.render.backend = vismo::parse_backend(std::string(value));
    else if (flag == "--threads") o.render.threads = parse_number<int>(flag, value);
    else if (flag == "--batch") o.render.batch_size = parse_number<int>(flag, value);
    else if (flag == "--step") o.render.step = parse_number<float>(flag, value);
    else if (flag == "--refine") o.render.refine_iterations = parse_number<int>(flag, value);
    else if (flag == "--block") o.render.block_size = parse_number<int>(flag, value);
    else if (flag == "--refinement") o.render.refinement = parse_refinement(value);
    else if (flag == "--normals") o.render.normals = parse_normals(value);
    else if (flag == "--composite") { vismo::parse_composite_strategy(std::string(value)); o.composite = value; }
    else if (flag == "--out") o.out = value;
    else if (flag == "--repeat") o.repeat = parse_number<int>(flag, value);
    else throw UsageError("unknown flag '" + std::string(flag) + "' (see --help)");
  }
  if (o.eye.has_value() != o.target.has_value()) throw UsageError("--eye and --target go together");
  if (o.repeat < 1) throw UsageError("--repeat: need at least 1");
  if (o.width <= 0 || o.height <= 0) throw UsageError("--width/--height: must be positive");
  return o;
}

// The slice flags, once the domain (and so the centre of the whole box) is known.
void parse_slice_flags(Options& o) {
  const vismo::Vec3d centre{o.data.P / 2.0, 0.5, 0.5};
  for (const auto& [flag, value] : o.slice_flags) vismo::spheres::parse_slice_flag(flag, value, centre, o.slice);
  if (o.slice.plane && o.accuracy && o.level_given)
    throw UsageError("--accuracy: measures the isosurface or the slice alone; drop --slice or --level");
  if (o.slice.plane && (o.sweep || o.table1 || o.composite_table))
    throw UsageError("--sweep/--table1/--composite-table: isosurface studies; drop --slice");
}

// What the scene holds, as --json reports it.
std::string scene_name(const Options& o) {
  if (!o.slice.plane) return "isosurface";
  return o.level_given ? "slice+isosurface" : "slice";
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

void print_json(const Options& o, const vismo::RenderStats& st, double data_s,
                const std::optional<vismo::spheres::Accuracy>& acc,
                const std::optional<vismo::spheres::SliceAccuracy>& slice_acc) {
  std::ostringstream j;
  j.precision(9);
  const auto& s = st.stages;
  j << "{\"stages_s\": {\"block_survey\": " << s.block_survey << ", \"ray_queue\": " << s.ray_queue
    << ", \"ray_casting\": " << s.ray_casting << ", \"compaction\": " << s.compaction
    << ", \"compositing\": " << s.compositing << ", \"output\": " << s.output << ", \"slices\": " << s.slices << "}"
    << ", \"total_s\": " << st.total << ", \"avg_live_lanes\": " << st.avg_live_lanes()
    << ", \"batch_size\": " << st.batch_size << ", \"backend\": " << json_string(st.backend)
    << ", \"simd_target\": " << json_string(st.simd_target) << ", \"threads\": " << st.threads
    << ", \"ranks\": " << st.ranks << ", \"width\": " << o.width << ", \"height\": " << o.height
    << ", \"P\": " << o.data.P << ", \"n\": " << o.data.n << ", \"K\": " << o.data.K << ", \"s\": " << o.data.s
    << ", \"spheres\": " << o.data.sphere_count() << ", \"view\": " << json_string(o.eye ? "custom" : o.view)
    << ", \"step\": " << o.render.step << ", \"refine\": " << o.render.refine_iterations << ", \"block_size\": " << o.render.block_size
    << ", \"blocks\": " << st.blocks << ", \"pixels\": " << st.pixels << ", \"rays_queued\": " << st.rays_queued
    << ", \"batch_steps\": " << st.batch_steps << ", \"samples\": " << st.samples << ", \"hits\": " << st.hits
    << ", \"repeat\": " << o.repeat << ", \"data_generation_s\": " << data_s
    << ", \"out\": " << json_string(o.out) << ", \"composite\": " << json_string(o.composite_used)
    << ", \"scene\": " << json_string(scene_name(o)) << ", \"slice_pixels\": " << st.slice_pixels;
  if (o.slice.plane) {
    const vismo::Plane& p = *o.slice.plane;
    j << ", \"slice\": {\"plane\": " << json_string(o.slice.plane_text) << ", \"point\": [" << p.point.x << ", "
      << p.point.y << ", " << p.point.z << "], \"normal\": [" << p.normal.x << ", " << p.normal.y << ", "
      << p.normal.z << "], \"colormap\": " << json_string(o.slice.colormap) << ", \"range\": ";
    if (o.slice.range) j << "[" << o.slice.range->lo << ", " << o.slice.range->hi << "]";
    else j << "null";
    j << "}";
  }
  if (acc) {
    j << ", \"accuracy\": {\"true_hit_pixels\": " << acc->true_hit_pixels
      << ", \"mismatched_pixels\": " << acc->mismatched_pixels << ", \"coverage_mismatch\": " << acc->coverage_mismatch
      << ", \"depth_rms_h\": " << acc->depth_rms_h << ", \"depth_p99_h\": " << acc->depth_p99_h
      << ", \"depth_max_h\": " << acc->depth_max_h << ", \"normal_rms_deg\": " << acc->normal_rms_deg
      << ", \"normal_p99_deg\": " << acc->normal_p99_deg << ", \"normal_max_deg\": " << acc->normal_max_deg
      << ", \"psnr_db\": " << acc->psnr_db << "}";
  }
  if (slice_acc) {
    j << ", \"slice_accuracy\": {\"slice_pixels\": " << slice_acc->slice_pixels
      << ", \"mismatched_pixels\": " << slice_acc->mismatched_pixels
      << ", \"max_error_levels\": " << slice_acc->max_error_levels
      << ", \"rms_error_levels\": " << slice_acc->rms_error_levels << ", \"psnr_db\": " << slice_acc->psnr_db << "}";
  }
  j << "}\n";
  std::cout << j.str();
}

void print_table(const Options& o, const vismo::RenderStats& st, double data_s,
                 const std::optional<vismo::spheres::Accuracy>& acc,
                 const std::optional<vismo::spheres::SliceAccuracy>& slice_acc) {
  const auto& s = st.stages;
  std::printf("synthetic spheres: P=%d n=%d K=%d s=%g (%d spheres), %s view, %dx%d\n", o.data.P, o.data.n,
              o.data.K, o.data.s, o.data.sphere_count(), o.eye ? "custom" : o.view.c_str(), o.width, o.height);
  std::printf("backend %s (SIMD target %s), %d thread(s), batch %d, step %g voxels, refine %d, block %d\n",
              st.backend.c_str(), st.simd_target.c_str(), st.threads, st.batch_size, o.render.step,
              o.render.refine_iterations, o.render.block_size);
  if (st.ranks > 1) std::printf("%d MPI ranks (%d blocks), compositing %s\n", st.ranks, st.blocks, o.composite_used.c_str());
  if (o.slice.plane)
    std::printf("scene %s: slice %s, colormap %s, range %s\n", scene_name(o).c_str(), o.slice.plane_text.c_str(),
                o.slice.colormap.c_str(),
                o.slice.range ? (std::to_string(o.slice.range->lo) + "," + std::to_string(o.slice.range->hi)).c_str()
                              : "the data's");
  std::printf("data generation (not counted): %.3f s\n\n", data_s);
  std::printf("  %-14s %10s\n", "stage", "seconds");
  const std::pair<const char*, double> rows[] = {{"block survey", s.block_survey}, {"ray queue", s.ray_queue},
                                                 {"ray casting", s.ray_casting},   {"compaction", s.compaction},
                                                 {"compositing", s.compositing},   {"output", s.output},
                                                 {"slices", s.slices}};
  for (const auto& [name, sec] : rows) std::printf("  %-14s %10.4f\n", name, sec);
  std::printf("  %-14s %10.4f%s\n\n", "total", st.total, o.repeat > 1 ? "  (median of repeats)" : "");
  std::printf("rays queued %llu of %llu pixels x %d blocks; avg live lanes %.1f of %d; %llu samples, %llu hits\n",
              static_cast<unsigned long long>(st.rays_queued), static_cast<unsigned long long>(st.pixels),
              st.blocks, st.avg_live_lanes(), st.batch_size, static_cast<unsigned long long>(st.samples),
              static_cast<unsigned long long>(st.hits));
  if (o.slice.plane)
    std::printf("slice pixels %llu (coloured without marching)\n", static_cast<unsigned long long>(st.slice_pixels));
  if (acc) {
    std::printf("\naccuracy against the analytic spheres:\n");
    std::printf("  coverage mismatch %.5f%% (%lld of %lld hit pixels)\n", 100.0 * acc->coverage_mismatch,
                static_cast<long long>(acc->mismatched_pixels), static_cast<long long>(acc->true_hit_pixels));
    std::printf("  depth error (h): rms %.4f  p99 %.4f  max %.3f\n", acc->depth_rms_h, acc->depth_p99_h,
                acc->depth_max_h);
    std::printf("  normal error (deg): rms %.4f  p99 %.4f  max %.3f\n", acc->normal_rms_deg, acc->normal_p99_deg,
                acc->normal_max_deg);
    std::printf("  PSNR %.2f dB\n", acc->psnr_db);
  }
  if (slice_acc) {
    std::printf("\nslice against the colormap of the analytic field:\n");
    std::printf("  %lld slice pixels, %lld shown or hidden wrongly\n", static_cast<long long>(slice_acc->slice_pixels),
                static_cast<long long>(slice_acc->mismatched_pixels));
    std::printf("  colour error (1/255): rms %.4f  max %.3f\n", slice_acc->rms_error_levels, slice_acc->max_error_levels);
    std::printf("  PSNR %.2f dB\n", slice_acc->psnr_db);
  }
  if (!o.out.empty()) std::printf("\nwrote %s\n", std::filesystem::absolute(o.out).c_str());
}

int run_on(vismo::spheres::ProcessGroup& group, Options o) {
  if (group.distributed()) {
    // One subdomain per rank unless --P says otherwise (then contiguous runs of them).
    if (!o.P_given) o.data.P = group.size();
    if (o.accuracy) throw UsageError("--accuracy: needs one process (normals are not composited across ranks)");
    o.composite_used = vismo::composite_strategy_name(
        o.composite == "auto" ? vismo::default_composite_strategy(group.size())
                              : vismo::parse_composite_strategy(o.composite));
  }
  vismo::spheres::validate(o.data);
  parse_slice_flags(o);
  vismo::CompositeOptions composite;
  composite.strategy = vismo::parse_composite_strategy(o.composite);
  if (o.table1 || o.composite_table) {
    vismo::spheres::Table1Settings t;
    t.base = o.data;
    t.view = o.view;
    t.width = o.width;
    t.height = o.height;
    t.render = o.render;
    t.composite = composite;
    t.repeat = o.repeat > 1 ? o.repeat : 3;
    t.composite_only = o.composite_table;
    vismo::spheres::run_table1(group, t);
    return 0;
  }

  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<float> values = vismo::spheres::make_subdomain(o.data);
  const std::vector<vismo::AnyField> blocks = vismo::spheres::rank_blocks(group, values, o.data);
  const double data_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  vismo::Scene scene;
  // A slice alone unless --level asks for the isosurface as well.
  if (!o.slice.plane || o.level_given) scene.isosurfaces.push_back(vismo::Isosurface{o.level});
  if (o.slice.plane) scene.slices.push_back(vismo::spheres::make_slice(o.slice));
  scene.width = o.width;
  scene.height = o.height;
  scene.camera = o.eye ? vismo::Camera::perspective(*o.eye, *o.target, {0, 1, 0}, o.fov)
                       : vismo::spheres::view_camera(o.view, o.data);
  scene.options = o.render;
  scene.options.store_normals = o.accuracy;
  scene.output = o.out;

  if (o.sweep) {
    vismo::spheres::run_sweep(blocks, scene, o.data, o.repeat);
    return 0;
  }

  // The writer module loads on first use; load it before the clock starts
  // so that a single render's output stage is the encoding alone.
  if (!o.out.empty() && group.rank() == 0) vismo::load_image_writer();
  std::vector<vismo::spheres::Frame> runs;
  const int renders = o.repeat > 1 ? o.repeat + 1 : 1;  // one warm-up when repeating
  for (int i = 0; i < renders; ++i) {
    vismo::spheres::Frame frame = vismo::spheres::render_frame(group, blocks, scene, composite);
    // Only --accuracy looks at the image again; freeing it lets the next
    // frame reuse its buffers.
    if (!o.accuracy) frame.image = vismo::Image();
    runs.push_back(std::move(frame));
  }
  if (renders > 1) runs.erase(runs.begin());
  std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.stats.total < b.stats.total; });
  const vismo::spheres::Frame& median = runs[runs.size() / 2];
  if (group.rank() != 0) return 0;

  std::optional<vismo::spheres::Accuracy> acc;
  std::optional<vismo::spheres::SliceAccuracy> slice_acc;
  if (o.accuracy && !o.slice.plane) acc = vismo::spheres::measure_accuracy(median.image, *scene.camera, o.data, scene);
  if (o.accuracy && o.slice.plane) {
    // The range the library took: the data's extremes unless --range gave one.
    vismo::Scene measured = scene;
    if (!measured.slices[0].range) {
      const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
      measured.slices[0].range = vismo::ValueRange{*lo, *hi};
    }
    slice_acc = vismo::spheres::measure_slice_accuracy(median.image, *scene.camera, o.data, measured);
  }
  if (o.json) print_json(o, median.stats, data_s, acc, slice_acc);
  else print_table(o, median.stats, data_s, acc, slice_acc);
  return 0;
}

int run(int argc, char** argv) {
  const Options o = parse(argc, argv);
  vismo::spheres::ProcessGroup group(argc, argv);
  // Distributed errors reach every rank alike (render_distributed agrees on
  // them); rank 0 reports, the others only exit with the same status.
  try {
    return run_on(group, o);
  } catch (const UsageError&) {
    if (group.rank() == 0) throw;
    return 2;
  } catch (const vismo::InvalidArgument&) {
    if (group.rank() == 0) throw;
    return 2;
  } catch (const vismo::Error&) {
    if (group.rank() == 0) throw;
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "synthetic_spheres: " << e.what() << "\n";
    return 2;
  } catch (const vismo::InvalidArgument& e) {
    std::cerr << "synthetic_spheres: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "synthetic_spheres: error: " << e.what() << "\n";
    return 1;
  }
}
