// synthetic_spheres: renders the paper's sphere scenes (section 3) and
// reports per-stage times, the average live lanes and, on request, the
// errors against the analytic spheres. Flags and --json keys are a contract.
#include <algorithm>
#include <charconv>
#include <cmath>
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
#ifdef VISMO_SPHERES_WITH_INSITU
#include "config_run.hpp"
#endif
#include "sweep.hpp"
#include "table1.hpp"
#include "volume_sweep.hpp"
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
  --ownership M   shared | disjoint (default shared: neighbouring subdomains share
                  their face nodes; disjoint: each owns its nodes alone and keeps
                  --ghost layers filled from the analytic field, as finite-difference
                  codes hold their data; docs/compositing.md)
  --ghost G       ghost layers of --ownership disjoint (default 1; 0 for shared)
  --fetch-ghosts on|off  with fewer than 2 ghost layers: fetch the layers a subdomain
                  lacks from its neighbours for the frame (default on), or render
                  the arrays as they are (one-sided differences at their faces)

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
  --batch N       rays per batch, 1 to 1024 (default 256)
  --step X        sampling step in voxels (default 1)
  --stepping M    fixed | adaptive (default adaptive: steps of --step near the level,
                  longer where the field's largest neighbour difference shows no
                  level can be reached, so a leap skips no crossing)
  --volume-step X sampling step in voxels of a volume without isosurfaces, or auto
                  (the default): chosen per frame from the transfer function and the
                  field (docs/accuracy.md, "The automatic step"; --json: march_step);
                  --step sets the step of scenes with isosurfaces, --mixed among them,
                  near their isosurfaces and slices; where only the volume can change
                  the image they step by up to this (--json: volume_march_step)
  --refine N      hit refinement iterations (default 3)
  --block N       block-skipping macro cell edge in cells, 0 = no skipping, or auto
                  (default: 4, a volume alone at a step of 2 or more up to 16;
                  --json block_size says what the frame took)
  --refinement M  hit refinement: linear | illinois | bisection | exact (default
                  illinois; exact solves the interpolant's cubic per cell, ignoring --step)
  --hit-correction M  none | quadratic (default quadratic): moves each first hit one
                  Newton step onto the interpolant corrected by second differences
                  (exact for quadratic fields), and checks rays that graze a level
                  against it: small spheres keep their true size and silhouette
  --normals M     central | forward | none (default central)
  --arithmetic A  float | double (default float): double solves each pixel's first hit
                  again in double precision after the float march (HitArithmetic)
  --composite S   auto | binary-swap | radix-k | direct-send: how ranks composite (default auto)

Scenes beyond the isosurface:
  --volume        volume rendering of the field: a Gaussian extinction bump around
                  --tf-centre, emission-absorption front to back, no isosurface
  --mixed         the isosurface at --level semi-transparent (opacity 0.5), an
                  opaque slice z = 0.3 behind the sphere centres, and the volume
                  with its bump around --tf-centre (default 0.5 here: a glowing core)
  --tf-centre X   field value of the extinction bump's peak (default 1.0, the
                  sphere surfaces; 0.5 with --mixed)
  --tf-width X    standard deviation of the bump in field units (default 0.1: a
                  shell 0.04 thick in world units around each K = 1 sphere)
  --tf-opacity X  peak extinction per unit length, the unit being 1 in world units
                  (one subdomain's edge) (default 6: a ray through a K = 1 shell
                  keeps exp(-0.6) of the light at each crossing, so the shells show
                  as glowing rims with their insides visible)
  --jitter        offset each ray's first sample by a fixed per-pixel fraction of
                  a step: trades banding for noise
  --volume-shading  light volume samples by the gradient (six more samples each)
  --volume-integration M  auto | trapezoid | preintegrated (default trapezoid; auto:
                  preintegrated for --volume, trapezoid where an isosurface sets the
                  step, as in --mixed): how the transfer function is integrated between two
                  samples; preintegrated integrates it exactly along the field's
                  linear change (Engel, Kraus and Ertl 2001), so larger steps keep
                  the image

%SLICES%
Output and reporting:
  --out FILE      write the image (PNG, or any format OpenImageIO writes, by extension)
  --png-level N   zlib level of a PNG written by --out or --table1: 0 (stored: 6.3 MB
                  at 2048x1024, faster than 1 only for busy images) to 9 (smallest)
                  (default 1)
  --repeat N      render N times after one warm-up render; report the median (default 1)
  --accuracy      measure coverage, depth, normal and PSNR errors against the analytic spheres;
                  with --slice (and no --level): colour errors against the colormap
                  of the analytic field
  --sweep         render over a grid of step, refinement, normals, block size and
                  arithmetic settings (one varied at a time around the given ones) and print
                  time and accuracy per setting as a Markdown table, with the
                  Pareto front; --repeat sets renders per setting (default 1).
                  With --volume or --mixed: steps 8 down to 0.5 voxels (--step and
                  --volume-step together), each with both --volume-integration, against
                  a reference at step 0.0625 (trapezoid; largest and RMS colour
                  difference), the settings interleaved in each of --repeat rounds
  --sweep-steps LIST  with --sweep and --volume or --mixed: only these steps, comma
                  separated, 'auto' for --volume-step auto (e.g. 1,auto)
  --json          print one JSON object on stdout instead of the table
  --table1        the paper's Table 1 (K = 1..4 x s = 1, 1/2, 1/4), stage breakdown,
                  section 3.3 cases and compositing per strategy (median of --repeat, default 3)
  --composite-table  only the compositing-per-strategy part of --table1
  --config FILE   scenes, views, triggers and output from a vismo::Renderer YAML file
                  (docs/config.md); the dataset from the flags above, its field named
                  'distance'. Publishes --steps steps (time = step) and prints, per
                  step, the images and how long publish blocked
  --steps N       publishes with --config (default 1)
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
  vismo::ImageWriteOptions output_options;
  int repeat = 1;
  bool accuracy = false;
  bool json = false;
  bool sweep = false;
  std::vector<float> sweep_steps;  // empty: the volume sweep's own steps
  std::string composite = "auto";
  bool table1 = false, composite_table = false;
  bool P_given = false;
  std::string scene = "isosurface";  // isosurface | volume | mixed
  std::optional<double> tf_centre;
  double tf_width = 0.1, tf_opacity = 6.0;
  bool volume_shading = false;
  std::string composite_used = "none";  // what ran: "none" for one process
  std::string config;                   // --config FILE: the Renderer path
  int steps = 1;
  bool disjoint = false;  // --ownership disjoint
  int ghost = 0;          // --ghost (1 by default when disjoint)
  bool ghost_given = false;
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

// Comma-separated steps in voxels, "auto" for kAutomaticVolumeStep.
std::vector<float> parse_steps(std::string_view flag, std::string_view text) {
  std::vector<float> steps;
  while (true) {
    const std::size_t comma = text.find(',');
    const std::string_view one = text.substr(0, comma);
    const float step = one == "auto" ? vismo::kAutomaticVolumeStep : parse_number<float>(flag, one);
    if (one != "auto" && !(step > 0.0f)) throw UsageError(std::string(flag) + ": steps must be positive or auto");
    steps.push_back(step);
    if (comma == std::string_view::npos) return steps;
    text = text.substr(comma + 1);
  }
}

vismo::HitRefinement parse_refinement(std::string_view v) {
  if (v == "linear") return vismo::HitRefinement::linear;
  if (v == "illinois") return vismo::HitRefinement::illinois;
  if (v == "bisection") return vismo::HitRefinement::bisection;
  if (v == "exact") return vismo::HitRefinement::exact;
  throw UsageError("--refinement: expected linear, illinois, bisection or exact, got '" + std::string(v) + "'");
}

vismo::Stepping parse_stepping(std::string_view v) {
  if (v == "fixed") return vismo::Stepping::fixed;
  if (v == "adaptive") return vismo::Stepping::adaptive;
  throw UsageError("--stepping: expected fixed or adaptive, got '" + std::string(v) + "'");
}

const char* volume_integration_name(vismo::VolumeIntegration v) {
  switch (v) {
    case vismo::VolumeIntegration::trapezoid: return "trapezoid";
    case vismo::VolumeIntegration::preintegrated: return "preintegrated";
    default: return "auto";
  }
}

vismo::VolumeIntegration parse_volume_integration(std::string_view v) {
  if (v == "auto") return vismo::VolumeIntegration::automatic;
  if (v == "trapezoid") return vismo::VolumeIntegration::trapezoid;
  if (v == "preintegrated") return vismo::VolumeIntegration::preintegrated;
  throw UsageError("--volume-integration: expected auto, trapezoid or preintegrated, got '" + std::string(v) + "'");
}

vismo::HitCorrection parse_hit_correction(std::string_view v) {
  if (v == "none") return vismo::HitCorrection::none;
  if (v == "quadratic") return vismo::HitCorrection::quadratic;
  throw UsageError("--hit-correction: expected none or quadratic, got '" + std::string(v) + "'");
}

vismo::HitArithmetic parse_arithmetic(std::string_view v) {
  if (v == "float") return vismo::HitArithmetic::float32;
  if (v == "double") return vismo::HitArithmetic::float64;
  throw UsageError("--arithmetic: expected float or double, got '" + std::string(v) + "'");
}

const char* arithmetic_name(vismo::HitArithmetic a) {
  return a == vismo::HitArithmetic::float64 ? "double" : "float";
}

// --block as given, or with auto the macro cells' edge the frame took.
int block_size_used(const Options& o, const vismo::RenderStats& st) {
  return o.render.block_size == vismo::kAutomaticBlockSize ? st.block_size : o.render.block_size;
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
    if (flag == "--volume") { o.scene = "volume"; continue; }
    if (flag == "--mixed") { o.scene = "mixed"; continue; }
    if (flag == "--jitter") { o.render.jitter = true; continue; }
    if (flag == "--volume-shading") { o.volume_shading = true; continue; }
    if (i + 1 >= argc) throw UsageError(std::string(flag) + ": missing value (or unknown flag)");
    const std::string_view value = argv[++i];
    if (flag == "--P") { o.data.P = parse_number<int>(flag, value); o.P_given = true; }
    else if (flag == "--n") o.data.n = parse_number<int>(flag, value);
    else if (flag == "--K") o.data.K = parse_number<int>(flag, value);
    else if (flag == "--s") o.data.s = parse_number<double>(flag, value);
    else if (flag == "--level") { o.level = parse_number<double>(flag, value); o.level_given = true; }
    else if (flag == "--slice" || flag == "--slice-plane" || flag == "--colormap" || flag == "--range")
      o.slice_flags.emplace_back(flag, value);
    else if (flag == "--ownership") {
      if (value != "shared" && value != "disjoint")
        throw UsageError("--ownership: expected shared or disjoint, got '" + std::string(value) + "'");
      o.disjoint = value == "disjoint";
    } else if (flag == "--ghost") { o.ghost = parse_number<int>(flag, value); o.ghost_given = true; }
    else if (flag == "--fetch-ghosts") {
      if (value != "on" && value != "off")
        throw UsageError("--fetch-ghosts: expected on or off, got '" + std::string(value) + "'");
      o.render.fetch_ghost_layers = value == "on";
    }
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
    else if (flag == "--volume-step")
      o.render.volume_step = value == "auto" ? vismo::kAutomaticVolumeStep : parse_number<float>(flag, value);
    else if (flag == "--hit-correction") o.render.hit_correction = parse_hit_correction(value);
    else if (flag == "--stepping") o.render.stepping = parse_stepping(value);
    else if (flag == "--volume-integration") o.render.volume_integration = parse_volume_integration(value);
    else if (flag == "--refine") o.render.refine_iterations = parse_number<int>(flag, value);
    else if (flag == "--block")
      o.render.block_size = value == "auto" ? vismo::kAutomaticBlockSize : parse_number<int>(flag, value);
    else if (flag == "--refinement") o.render.refinement = parse_refinement(value);
    else if (flag == "--normals") o.render.normals = parse_normals(value);
    else if (flag == "--arithmetic")
      o.render.hit_arithmetic = parse_arithmetic(value);
    else if (flag == "--composite") { vismo::parse_composite_strategy(std::string(value)); o.composite = value; }
    else if (flag == "--tf-centre") o.tf_centre = parse_number<double>(flag, value);
    else if (flag == "--tf-width") o.tf_width = parse_number<double>(flag, value);
    else if (flag == "--tf-opacity") o.tf_opacity = parse_number<double>(flag, value);
    else if (flag == "--out") o.out = value;
    else if (flag == "--png-level")
      o.output_options.png_compression = parse_number<int>(flag, value);
    else if (flag == "--repeat") o.repeat = parse_number<int>(flag, value);
    else if (flag == "--sweep-steps") o.sweep_steps = parse_steps(flag, value);
    else if (flag == "--config") o.config = value;
    else if (flag == "--steps") o.steps = parse_number<int>(flag, value);
    else throw UsageError("unknown flag '" + std::string(flag) + "' (see --help)");
  }
  if (o.eye.has_value() != o.target.has_value()) throw UsageError("--eye and --target go together");
  if (o.repeat < 1) throw UsageError("--repeat: need at least 1");
  if (o.steps < 1) throw UsageError("--steps: need at least 1");
  if (!o.config.empty() && (o.table1 || o.composite_table || o.sweep || o.accuracy))
    throw UsageError("--config: renders what the file says; --table1, --sweep and --accuracy do not go with it");
  if (!(o.tf_width > 0.0) || !std::isfinite(o.tf_width)) throw UsageError("--tf-width: must be positive");
  if (!(o.tf_opacity >= 0.0) || !std::isfinite(o.tf_opacity)) throw UsageError("--tf-opacity: must be >= 0");
  if (o.scene != "isosurface" && (o.accuracy || o.table1 || o.composite_table))
    throw UsageError("--accuracy, --table1 and --composite-table measure the isosurface scene only");
  if (o.width <= 0 || o.height <= 0) throw UsageError("--width/--height: must be positive");
  if (o.output_options.png_compression < 0 || o.output_options.png_compression > 9)
    throw UsageError("--png-level: must be 0 to 9");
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
  if (o.scene != "isosurface") return o.scene;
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

double tf_centre(const Options& o) { return o.tf_centre.value_or(o.scene == "mixed" ? 0.5 : 1.0); }

// The scene --volume / --mixed ask for (the isosurface scene otherwise).
void add_scene_elements(const Options& o, vismo::Scene& scene) {
  // Dark red through orange to pale yellow across the bump's +-4 widths.
  const vismo::Colormap glow({{0.0, {0.35f, 0.02f, 0.02f}}, {0.5, {1.0f, 0.45f, 0.05f}}, {1.0, {1.0f, 0.95f, 0.6f}}});
  const vismo::Colormap volume_colors = o.slice.colormap_given ? vismo::Colormap::named(o.slice.colormap) : glow;
  const double centre = tf_centre(o);
  scene.volume = vismo::Volume{"", vismo::TransferFunction::gaussian(centre, o.tf_width, o.tf_opacity, volume_colors,
                                                                     centre - 4 * o.tf_width, centre + 4 * o.tf_width),
                               o.volume_shading};
  if (o.scene == "mixed") scene.isosurfaces.push_back(vismo::Isosurface{o.level, {1.0f, 0.8f, 0.3f}, 0.5f});
  if (o.slice.plane) {
    scene.slices.push_back(vismo::spheres::make_slice(o.slice));
  } else if (o.scene == "mixed") {
    // Behind the sphere centres, facing the front view: the field's
    // colormap as a backdrop that the translucent content sits in front of.
    vismo::Slice slice;
    slice.plane = {{o.data.P * 0.5, 0.5, 0.3}, {0, 0, 1}};
    slice.range = o.slice.range.value_or(vismo::ValueRange{0.0, 2.0});
    slice.colormap = vismo::Colormap::named(o.slice.colormap == "grey" ? "viridis" : o.slice.colormap);
    scene.slices.push_back(slice);
  }
}

std::string int_array(const std::vector<int>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + std::to_string(v[i]);
  return s + "]";
}

void print_json(const Options& o, const vismo::RenderStats& st, double data_s,
                const std::optional<vismo::spheres::Accuracy>& acc,
                const std::optional<vismo::spheres::SliceAccuracy>& slice_acc) {
  std::ostringstream j;
  j.precision(9);
  const auto& s = st.stages;
  j << "{\"stages_s\": {\"block_survey\": " << s.block_survey << ", \"ray_queue\": " << s.ray_queue
    << ", \"ray_casting\": " << s.ray_casting << ", \"compaction\": " << s.compaction
    << ", \"compositing\": " << s.compositing << ", \"output\": " << s.output << ", \"slices\": " << s.slices
    << ", \"volume_gradient\": " << s.volume_gradient << ", \"ghost_layers\": " << s.ghost_layers << "}"
    << ", \"total_s\": " << st.total << ", \"avg_live_lanes\": " << st.avg_live_lanes()
    << ", \"batch_size\": " << st.batch_size << ", \"backend\": " << json_string(st.backend)
    << ", \"simd_target\": " << json_string(st.simd_target) << ", \"threads\": " << st.threads
    << ", \"threads_used\": " << int_array(st.threads_per_rank)
    << ", \"ranks\": " << st.ranks << ", \"width\": " << o.width << ", \"height\": " << o.height
    << ", \"P\": " << o.data.P << ", \"n\": " << o.data.n << ", \"K\": " << o.data.K
    << ", \"s\": " << o.data.s << ", \"spheres\": " << o.data.sphere_count()
    << ", \"view\": " << json_string(o.eye ? "custom" : o.view) << ", \"step\": " << o.render.step
    << ", \"volume_step\": " << o.render.volume_step << ", \"march_step\": " << st.step
    << ", \"volume_march_step\": " << st.volume_step
    << ", \"volume_integration\": "
    << json_string(volume_integration_name(o.render.volume_integration))
    << ", \"stepping\": "
    << json_string(o.render.stepping == vismo::Stepping::adaptive ? "adaptive" : "fixed")
    << ", \"hit_correction\": "
    << json_string(o.render.hit_correction == vismo::HitCorrection::quadratic ? "quadratic" : "none")
    << ", \"refine\": " << o.render.refine_iterations << ", \"block_size\": " << block_size_used(o, st)
    << ", \"arithmetic\": " << json_string(arithmetic_name(o.render.hit_arithmetic))
    << ", \"blocks\": " << st.blocks << ", \"pixels\": " << st.pixels
    << ", \"rays_queued\": " << st.rays_queued << ", \"batch_steps\": " << st.batch_steps
    << ", \"samples\": " << st.samples << ", \"hits\": " << st.hits
    << ", \"walk_queries\": " << st.walk.queries << ", \"walk_vector_steps\": " << st.walk.vector_steps
    << ", \"walk_lane_steps\": " << st.walk.lane_steps << ", \"repeat\": " << o.repeat
    << ", \"data_generation_s\": " << data_s << ", \"out\": " << json_string(o.out)
    << ", \"png_level\": " << o.output_options.png_compression
    << ", \"composite\": " << json_string(o.composite_used) << ", \"scene\": " << json_string(scene_name(o))
    << ", \"ownership\": " << json_string(o.disjoint ? "disjoint" : "shared") << ", \"ghost\": " << o.ghost
    << ", \"slice_pixels\": " << st.slice_pixels << ", \"fetch_ghosts\": " << (o.render.fetch_ghost_layers ? "true" : "false")
    << ", \"ghost_nodes_fetched\": " << st.ghost_nodes_fetched << ", \"jitter\": " << (o.render.jitter ? "true" : "false");
  if (o.scene != "isosurface")
    j << ", \"tf_centre\": " << tf_centre(o) << ", \"tf_width\": " << o.tf_width << ", \"tf_opacity\": " << o.tf_opacity;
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
      << ", \"mismatched_pixels\": " << acc->mismatched_pixels
      << ", \"missed_pixels\": " << acc->missed_pixels
      << ", \"coverage_mismatch\": " << acc->coverage_mismatch << ", \"depth_rms_h\": " << acc->depth_rms_h
      << ", \"depth_p99_h\": " << acc->depth_p99_h << ", \"depth_max_h\": " << acc->depth_max_h
      << ", \"normal_rms_deg\": " << acc->normal_rms_deg << ", \"normal_p99_deg\": " << acc->normal_p99_deg
      << ", \"normal_max_deg\": " << acc->normal_max_deg << ", \"psnr_db\": " << acc->psnr_db << "}";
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
  std::printf(
      "backend %s (SIMD target %s), %d thread(s), batch %d, step %g voxels (volume %g), refine %d, block %d, "
      "arithmetic %s\n",
      st.backend.c_str(), st.simd_target.c_str(), st.threads, st.batch_size, o.render.step, o.render.volume_step,
      o.render.refine_iterations, block_size_used(o, st), arithmetic_name(o.render.hit_arithmetic));
  if (st.ranks > 1) std::printf("%d MPI ranks (%d blocks), compositing %s\n", st.ranks, st.blocks, o.composite_used.c_str());
  if (o.scene != "isosurface")
    std::printf("scene %s: extinction bump at %g, width %g, peak %g per unit length%s\n", o.scene.c_str(),
                tf_centre(o), o.tf_width, o.tf_opacity, o.render.jitter ? ", jittered" : "");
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
                                                 {"slices", s.slices},             {"volume gradient", s.volume_gradient},
                                                 {"ghost layers", s.ghost_layers}};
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
    std::printf("  coverage mismatch %.5f%% (%lld of %lld hit pixels; %lld of them missed)\n",
                100.0 * acc->coverage_mismatch, static_cast<long long>(acc->mismatched_pixels),
                static_cast<long long>(acc->true_hit_pixels), static_cast<long long>(acc->missed_pixels));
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
  if (o.ghost_given && !o.disjoint && o.ghost != 0)
    throw UsageError("--ghost: only with --ownership disjoint (shared faces keep no ghost layers)");
  if (o.disjoint && !o.ghost_given) o.ghost = 1;
  if (o.disjoint && (o.table1 || o.composite_table || !o.config.empty()))
    throw UsageError("--ownership disjoint: not with --table1, --composite-table or --config (they build their own data)");
#ifdef VISMO_SPHERES_WITH_INSITU
  if (!o.config.empty()) return vismo::spheres::run_config(group, o.data, {o.config, o.steps, o.json});
#else
  if (!o.config.empty()) throw UsageError("--config: this build has no in-situ layer (VISMO_WITH_INSITU=OFF)");
#endif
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
    t.output_options = o.output_options;
    t.composite = composite;
    t.repeat = o.repeat > 1 ? o.repeat : 3;
    t.composite_only = o.composite_table;
    vismo::spheres::run_table1(group, t);
    return 0;
  }

  const auto t0 = std::chrono::steady_clock::now();
  // Shared faces: one array every subdomain's view reads. Disjoint: an
  // array per subdomain, ghosts included.
  std::vector<float> values;
  std::vector<vismo::spheres::DisjointBlock> disjoint_blocks;
  std::vector<vismo::AnyField> blocks;
  if (o.disjoint) {
    disjoint_blocks = vismo::spheres::rank_disjoint_blocks(group, o.data, o.ghost);
    for (const auto& b : disjoint_blocks) blocks.emplace_back(b.view());
  } else {
    values = vismo::spheres::make_subdomain(o.data);
    blocks = vismo::spheres::rank_blocks(group, values, o.data);
  }
  const double data_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  vismo::Scene scene;
  if (o.scene != "isosurface") {
    add_scene_elements(o, scene);
  } else {
    // A slice alone unless --level asks for the isosurface as well.
    if (!o.slice.plane || o.level_given) scene.isosurfaces.push_back(vismo::Isosurface{o.level});
    if (o.slice.plane) scene.slices.push_back(vismo::spheres::make_slice(o.slice));
  }
  scene.width = o.width;
  scene.height = o.height;
  scene.camera = o.eye ? vismo::Camera::perspective(*o.eye, *o.target, {0, 1, 0}, o.fov)
                       : vismo::spheres::view_camera(o.view, o.data);
  scene.options = o.render;
  scene.options.store_normals = o.accuracy;
  scene.output = o.out;
  scene.output_options = o.output_options;

  if (o.sweep && o.scene != "isosurface") {
    if (group.distributed()) throw UsageError("--sweep: needs one process");
    vismo::spheres::run_volume_sweep(group, blocks, scene, composite, o.repeat, o.sweep_steps);
    return 0;
  }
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
      if (values.empty()) values = vismo::spheres::make_subdomain(o.data);  // disjoint: same owned values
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
