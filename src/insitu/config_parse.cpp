// A validated configuration document to RendererConfig. Types and ranges
// were checked against the schema (config_validation.cpp); what is left
// here are the rules that tie several keys together.
#include <algorithm>
#include <cstdlib>
#include <limits>
#include <set>
#include <stdexcept>

#include "config.hpp"
#include "config_validation.hpp"
#include "vismo/detail/scene_settings.hpp"
#include "vismo/render.hpp"
#include "vismo/renderer.hpp"
#include "views.hpp"
#include "yaml_document.hpp"

namespace vismo::detail {
namespace {

// The key a frame check names first ("options.step must ...",
// "scene.volume.transfer.unit_distance must ...") as the path of the
// configuration key that sets it.
std::string configuration_key(const std::string& message) {
  std::string key = message.substr(0, message.find_first_of(" :"));
  const auto drop = [&](const std::string& part, const std::string& by) {
    for (std::size_t at; (at = key.find(part)) != std::string::npos;) key.replace(at, part.size(), by);
  };
  if (key.rfind("scene.", 0) == 0) key.erase(0, 6);
  drop("volume.transfer", "volume");
  drop(".plane.", ".");
  return key;
}

// The deepest node of `scene` along `key` ("options.step",
// "isosurfaces[2].level") that the file holds, and its path.
std::pair<YAML::Node, std::string> deepest_node(const YAML::Node& scene, const std::string& key) {
  YAML::Node node = scene;
  std::string found;
  std::size_t begin = 0;
  while (begin < key.size()) {
    const std::size_t end = std::min(key.find('.', begin), key.size());
    const std::string part = key.substr(begin, end - begin);
    const std::size_t bracket = part.find('[');
    const YAML::Node child = node[part.substr(0, bracket)];
    if (!child) break;
    YAML::Node next = child;
    if (bracket != std::string::npos) {
      const std::size_t index = std::strtoul(part.c_str() + bracket + 1, nullptr, 10);
      if (!child.IsSequence() || index >= child.size()) break;
      next = child[index];
    }
    node = next;
    found += "." + part;
    begin = end + 1;
  }
  return {node, found};
}

struct Builder {
  const std::string& file;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& message) const {
    fail_at(file, node.Mark(), path, message);
  }

  template <class T>
  static T get(const YAML::Node& map, const char* key, T fallback) {
    const YAML::Node n = map[key];
    return n ? n.as<T>() : fallback;
  }
  static Vec3d vec3(const YAML::Node& n) { return {n[0].as<double>(), n[1].as<double>(), n[2].as<double>()}; }
  static Color color(const YAML::Node& n) {
    return {n[0].as<float>(), n[1].as<float>(), n[2].as<float>()};
  }
  static std::optional<Vec3d> optional_vec3(const YAML::Node& map, const char* key) {
    const YAML::Node n = map[key];
    return n ? std::optional<Vec3d>(vec3(n)) : std::nullopt;
  }

  // Names become parts of file names and Cinema columns.
  void require_plain_name(const YAML::Node& n, const std::string& path) const {
    const std::string name = n.Scalar();
    if (name.empty() || name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.") !=
                            std::string::npos || name.find("..") != std::string::npos)
      fail(n, path, "'" + name + "' is not a plain name (letters, digits, '_', '-', '.')");
  }

  Colormap colormap(const YAML::Node& map, const std::string& path) const {
    const YAML::Node n = map["colormap"];
    if (!n) return Colormap::named("viridis");
    try {
      return Colormap::named(n.Scalar());
    } catch (const Error& e) {
      fail(n, path + ".colormap", e.what());
    }
  }

  OutputConfig output(const YAML::Node& n) const {
    OutputConfig out;
    if (!n) return out;
    out.directory = get<std::string>(n, "directory", out.directory);
    if (out.directory.empty()) fail(n["directory"], "output.directory", "is empty");
    if (const YAML::Node name = n["name"]) {
      try {
        out.name = FileNameTemplate(name.Scalar());
      } catch (const std::invalid_argument& e) {
        fail(name, "output.name", e.what());
      }
    }
    out.format = get<std::string>(n, "format", out.format);
    out.write_options.png_compression = get<int>(n, "png_level", out.write_options.png_compression);
    out.write_options.alpha = get<bool>(n, "alpha", out.write_options.alpha);
    out.asynchronous = get<bool>(n, "asynchronous", out.asynchronous);
    out.queue_depth = get<int>(n, "queue_depth", out.queue_depth);
    out.when_full = get<std::string>(n, "when_full", "wait") == "wait" ? WhenFull::wait : WhenFull::drop_oldest;
    out.writer_threads = get<int>(n, "writer_threads", out.writer_threads);
    out.spread = get<bool>(n, "spread", out.spread);
    return out;
  }

  Trigger trigger(const YAML::Node& n, const std::string& path) const {
    Trigger t;
    if (!n) return t;
    t.every_steps = get<std::int64_t>(n, "every_steps", 0);
    t.every_time = get<double>(n, "every_time", 0.0);
    if (const YAML::Node steps = n["at_steps"])
      for (const YAML::Node& s : steps) t.at_steps.push_back(s.as<std::int64_t>());
    if (const YAML::Node c = n["condition"]) {
      FieldCondition condition;
      condition.field = c["field"].Scalar();
      const std::string statistic = c["statistic"].Scalar();
      condition.statistic = statistic == "min"    ? FieldCondition::Statistic::min
                            : statistic == "mean" ? FieldCondition::Statistic::mean
                                                  : FieldCondition::Statistic::max;
      if (c["above"]) condition.above = c["above"].as<double>();
      if (c["below"]) condition.below = c["below"].as<double>();
      if (!condition.above && !condition.below) fail(c, path + ".condition", "needs 'above' or 'below' (or both)");
      t.condition = condition;
    }
    return t;
  }

  Isosurface isosurface(const YAML::Node& n, const std::string& path) const {
    Isosurface iso;
    iso.field = get<std::string>(n, "field", "");
    const bool level = static_cast<bool>(n["level"]), sigmas = static_cast<bool>(n["sigmas"]);
    if (level == sigmas) fail(n, path, "give exactly one of 'level' (a value) and 'sigmas' (mean + sigmas * sd)");
    if (level) iso.level = n["level"].as<double>();
    else iso.statistic = LevelStatistic{n["sigmas"].as<double>()};
    if (n["color"]) iso.color = color(n["color"]);
    iso.opacity = get<float>(n, "opacity", iso.opacity);
    return iso;
  }

  Slice slice(const YAML::Node& n, const std::string& path) const {
    Slice s;
    s.field = get<std::string>(n, "field", "");
    s.plane.point = vec3(n["point"]);
    if (n["normal"]) s.plane.normal = vec3(n["normal"]);
    if (!(length(s.plane.normal) > 0)) fail(n["normal"], path + ".normal", "is the zero vector");
    s.colormap = colormap(n, path);
    if (const YAML::Node r = n["range"]) s.range = ValueRange{r[0].as<double>(), r[1].as<double>()};
    if (s.range && s.range->lo > s.range->hi) fail(n["range"], path + ".range", "lo is above hi");
    s.opacity = get<float>(n, "opacity", s.opacity);
    return s;
  }

  Volume volume(const YAML::Node& n, const std::string& path) const {
    Volume v;
    v.field = get<std::string>(n, "field", "");
    const YAML::Node range = n["range"];
    const double lo = range[0].as<double>(), hi = range[1].as<double>();
    if (!(lo < hi)) fail(range, path + ".range", "needs lo below hi");
    const bool stops = static_cast<bool>(n["extinction"]), gaussian = static_cast<bool>(n["gaussian"]);
    if (stops == gaussian) fail(n, path, "give exactly one of 'extinction' (stops) and 'gaussian'");
    if (gaussian) {
      const YAML::Node g = n["gaussian"];
      v.transfer = TransferFunction::gaussian(g["centre"].as<double>(), g["width"].as<double>(),
                                              g["peak"].as<double>(), colormap(n, path), lo, hi);
    } else {
      v.transfer.colormap = colormap(n, path);
      v.transfer.range_lo = lo;
      v.transfer.range_hi = hi;
      double previous = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < n["extinction"].size(); ++i) {
        const YAML::Node stop = n["extinction"][i];
        const ExtinctionStop s{stop[0].as<double>(), stop[1].as<double>()};
        const std::string p = path + ".extinction[" + std::to_string(i) + "]";
        if (s.value < previous) fail(stop, p, "values must not decrease");
        if (s.extinction < 0) fail(stop, p, "extinction must not be negative");
        previous = s.value;
        v.transfer.extinction.push_back(s);
      }
    }
    v.transfer.unit_distance = get<double>(n, "unit_distance", v.transfer.unit_distance);
    v.shading = get<bool>(n, "shading", v.shading);
    return v;
  }

  RenderOptions options(const YAML::Node& n) const {
    RenderOptions o;
    if (!n) return o;
    o.step = get<float>(n, "step", o.step);
    o.volume_step = n["volume_step"] && n["volume_step"].IsScalar() && n["volume_step"].Scalar() == "auto"
                        ? kAutomaticVolumeStep
                        : get<float>(n, "volume_step", o.volume_step);
    o.stepping = get<std::string>(n, "stepping", "adaptive") == "fixed" ? Stepping::fixed : Stepping::adaptive;
    const std::string refinement = get<std::string>(n, "refinement", "illinois");
    o.refinement = refinement == "linear"      ? HitRefinement::linear
                   : refinement == "bisection" ? HitRefinement::bisection
                   : refinement == "exact"     ? HitRefinement::exact
                                               : HitRefinement::illinois;
    o.refine_iterations = get<int>(n, "refine_iterations", o.refine_iterations);
    o.hit_correction =
        get<std::string>(n, "hit_correction", "quadratic") == "none" ? HitCorrection::none : HitCorrection::quadratic;
    const std::string normals = get<std::string>(n, "normals", "central");
    o.normals = normals == "forward" ? NormalMode::forward : normals == "none" ? NormalMode::none : NormalMode::central;
    o.hit_arithmetic =
        get<std::string>(n, "hit_arithmetic", "float32") == "float64" ? HitArithmetic::float64 : HitArithmetic::float32;
    o.block_size = n["block_size"] && n["block_size"].IsScalar() && n["block_size"].Scalar() == "auto"
                       ? kAutomaticBlockSize
                       : get<int>(n, "block_size", o.block_size);
    o.opaque_threshold = get<float>(n, "opaque_threshold", o.opaque_threshold);
    o.batch_size = get<int>(n, "batch_size", o.batch_size);
    o.threads = get<int>(n, "threads", o.threads);
    o.backend = parse_backend(get<std::string>(n, "backend", "auto"));
    o.band_rows = get<int>(n, "band_rows", o.band_rows);
    o.jitter = get<bool>(n, "jitter", o.jitter);
    o.fetch_ghost_layers = get<bool>(n, "fetch_ghost_layers", o.fetch_ghost_layers);
    const std::string integration = get<std::string>(n, "volume_integration", "auto");
    o.volume_integration = integration == "preintegrated" ? VolumeIntegration::preintegrated
                           : integration == "trapezoid"   ? VolumeIntegration::trapezoid
                                                          : VolumeIntegration::automatic;
    return o;
  }

  // One entry of `views`: one view, or `count` of them around the axis.
  void views(const YAML::Node& n, const std::string& path, std::vector<ViewSpec>& out) const {
    require_plain_name(n["name"], path + ".name");
    ViewSpec v;
    v.name = n["name"].Scalar();
    v.eye = optional_vec3(n, "eye");
    v.target = optional_vec3(n, "target");
    v.up = optional_vec3(n, "up");
    v.fov_deg = get<double>(n, "fov", v.fov_deg);
    if (const YAML::Node axis = n["axis"]) v.axis = axis.Scalar() == "x" ? 0 : axis.Scalar() == "y" ? 1 : 2;
    v.azimuth_deg = get<double>(n, "azimuth", 0.0);
    v.elevation_deg = get<double>(n, "elevation", 0.0);
    if (n["distance"]) v.distance = n["distance"].as<double>();
    v.center = optional_vec3(n, "center");
    for (const char* orbit_key : {"azimuth", "elevation", "distance", "center", "count"})
      if (v.eye && n[orbit_key])
        fail(n[orbit_key], path + "." + orbit_key, "an orbit key in a view with an 'eye': give one or the other");
    if (!v.eye && v.target) fail(n["target"], path + ".target", "needs an 'eye' (orbit views look at 'center')");
    const int count = get<int>(n, "count", 0);
    if (count == 0) {
      fixed_camera(n, path, v);
      out.push_back(v);
      return;
    }
    for (int k = 0; k < count; ++k) {
      ViewSpec each = v;
      each.name = v.name + "_" + std::to_string(k);
      each.azimuth_deg = v.azimuth_deg + 360.0 * k / count;
      fixed_camera(n, path, each);
      out.push_back(each);
    }
  }

  SceneConfig scene(const YAML::Node& n, const std::string& path, const YAML::Node& root_image) const {
    SceneConfig s;
    require_plain_name(n["name"], path + ".name");
    s.name = n["name"].Scalar();
    s.trigger = trigger(n["trigger"], path + ".trigger");
    for (const YAML::Node& image : {root_image, n["image"]}) {
      if (!image) continue;
      s.scene.width = get<int>(image, "width", s.scene.width);
      s.scene.height = get<int>(image, "height", s.scene.height);
    }
    if (n["background"]) s.scene.background = color(n["background"]);
    if (const YAML::Node l = n["lighting"]) {
      s.scene.lighting.ambient = get<float>(l, "ambient", s.scene.lighting.ambient);
      s.scene.lighting.diffuse = get<float>(l, "diffuse", s.scene.lighting.diffuse);
    }
    const YAML::Node isos = n["isosurfaces"], slices = n["slices"];
    for (std::size_t i = 0; isos && i < isos.size(); ++i)
      s.scene.isosurfaces.push_back(isosurface(isos[i], path + ".isosurfaces[" + std::to_string(i) + "]"));
    for (std::size_t i = 0; slices && i < slices.size(); ++i)
      s.scene.slices.push_back(slice(slices[i], path + ".slices[" + std::to_string(i) + "]"));
    if (n["volume"]) s.scene.volume = volume(n["volume"], path + ".volume");
    if (s.scene.isosurfaces.empty() && s.scene.slices.empty() && !s.scene.volume)
      fail(n, path, "draws nothing: give 'isosurfaces', 'slices' or a 'volume'");
    s.scene.options = options(n["options"]);
    const YAML::Node view_list = n["views"];
    if (view_list.size() == 0) fail(view_list, path + ".views", "needs at least one view");
    for (std::size_t i = 0; i < view_list.size(); ++i)
      views(view_list[i], path + ".views[" + std::to_string(i) + "]", s.views);
    std::set<std::string> names;
    for (const ViewSpec& v : s.views)
      if (!names.insert(v.name).second) fail(view_list, path + ".views", "two views are called '" + v.name + "'");
    s.cinema = get<bool>(n, "cinema", false);
    drawable(n, path, s.scene);
    return s;
  }

  // What the ray caster refuses in any frame (a step below 1/1024, a level
  // beyond float, exact refinement with a volume, ...) is a mistake in the
  // file too: raised here, at its key, rather than at the first publish.
  void drawable(const YAML::Node& n, const std::string& path, Scene scene) const {
    // A field left unnamed means the first registered one, unknown here:
    // taken as the first one named, so no check fails that publish passes.
    std::string named;
    for (const Isosurface& iso : scene.isosurfaces)
      if (named.empty()) named = iso.field;
    for (Isosurface& iso : scene.isosurfaces)
      if (iso.field.empty()) iso.field = named;
    try {
      validate_scene_settings(scene);
    } catch (const InvalidArgument& e) {
      const auto [node, key] = deepest_node(n, configuration_key(e.what()));
      fail(node, path + key, e.what());
    }
  }

  // A view whose camera does not depend on the domain (an explicit one with
  // its target, an orbit with its centre and distance) is made here, so that
  // an eye on its target or an up along the view direction is found now.
  void fixed_camera(const YAML::Node& n, const std::string& path, const ViewSpec& v) const {
    if (v.eye ? !v.target : !(v.center && v.distance)) return;
    try {
      (void)view_camera(v, Box3{});
    } catch (const InvalidArgument& e) {
      const std::string message = e.what();
      const char* key = message.find("up is parallel") != std::string::npos ? "up"
                        : message.find("equals target") != std::string::npos ? "target"
                                                                            : "";
      const auto [node, found] = deepest_node(n, key);
      fail(node, path + found, message);
    }
  }
};

}  // namespace

RendererConfig parse_config(const std::string& text, const std::string& file) {
  const YAML::Node root = parse_yaml(text, file);
  validate(root, config_schema(), file);
  const Builder build{file};
  RendererConfig config;
  config.output = build.output(root["output"]);
  const YAML::Node scenes = root["scenes"];
  if (scenes.size() == 0) build.fail(scenes, "scenes", "needs at least one scene");
  std::set<std::string> names;
  for (std::size_t i = 0; i < scenes.size(); ++i) {
    const std::string path = "scenes[" + std::to_string(i) + "]";
    config.scenes.push_back(build.scene(scenes[i], path, root["image"]));
    if (!names.insert(config.scenes.back().name).second)
      build.fail(scenes[i]["name"], path + ".name", "another scene is called '" + config.scenes.back().name + "'");
  }
  return config;
}

}  // namespace vismo::detail
