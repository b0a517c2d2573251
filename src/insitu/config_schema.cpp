// The configuration's schema: what docs/config.md documents, key by key.
#include "config_schema.hpp"

#include <limits>

#include "vismo/detail/marcher.hpp"

namespace vismo::detail {
namespace {

using Kind = SchemaNode::Kind;
using Keys = std::vector<std::pair<std::string, SchemaNode>>;
constexpr double kInf = std::numeric_limits<double>::infinity();

SchemaNode node(Kind kind) {
  SchemaNode n;
  n.kind = kind;
  return n;
}
SchemaNode map(Keys keys) {
  SchemaNode n = node(Kind::map);
  n.keys = std::move(keys);
  return n;
}
SchemaNode sequence(SchemaNode element) {
  SchemaNode n = node(Kind::sequence);
  n.element.push_back(std::move(element));
  return n;
}
SchemaNode number(double lo = -kInf, double hi = kInf, bool lo_open = false, bool hi_open = false) {
  SchemaNode n = node(Kind::number);
  n.lo = lo;
  n.hi = hi;
  n.lo_open = lo_open;
  n.hi_open = hi_open;
  return n;
}
SchemaNode positive() { return number(0, kInf, true, false); }
SchemaNode integer(double lo, double hi) {
  SchemaNode n = node(Kind::integer);
  n.lo = lo;
  n.hi = hi;
  return n;
}
SchemaNode integers(double lo, double hi) {
  SchemaNode n = integer(lo, hi);
  n.kind = Kind::integers;
  return n;
}
SchemaNode choice(std::vector<std::string> choices) {
  SchemaNode n = node(Kind::choice);
  n.choices = std::move(choices);
  return n;
}
SchemaNode vec3(double lo = -kInf, double hi = kInf) {
  SchemaNode n = number(lo, hi);
  n.kind = Kind::vec3;
  return n;
}
SchemaNode numbers(int count) {
  SchemaNode n = number();
  n.kind = Kind::numbers;
  n.count = count;
  return n;
}
// A number that may also be one of `words`.
SchemaNode or_words(SchemaNode number, std::vector<std::string> words) {
  number.choices = std::move(words);
  return number;
}
SchemaNode required(SchemaNode n) {
  n.required = true;
  return n;
}

SchemaNode image_size() {
  return map({{"width", integer(1, 16384)}, {"height", integer(1, 16384)}});
}

SchemaNode output() {
  return map({{"directory", node(Kind::text)},
              {"name", node(Kind::text)},
              {"format", choice({"png", "exr", "jpg", "tif"})},
              {"png_level", integer(0, 9)},
              {"alpha", node(Kind::boolean)},
              {"asynchronous", node(Kind::boolean)},
              {"queue_depth", integer(1, 1024)},
              {"when_full", choice({"wait", "drop_oldest"})},
              {"writer_threads", integer(1, 16)},
              {"spread", node(Kind::boolean)}});
}

SchemaNode trigger() {
  return map({{"every_steps", integer(1, 1e15)},
              {"every_time", positive()},
              {"at_steps", integers(0, 1e15)},
              {"condition", map({{"field", required(node(Kind::text))},
                                 {"statistic", required(choice({"min", "max", "mean"}))},
                                 {"above", number()},
                                 {"below", number()}})}});
}

SchemaNode isosurface() {
  return map({{"field", node(Kind::text)},
              {"level", number()},
              {"sigmas", number()},
              {"color", vec3(0, 1)},
              {"opacity", number(0, 1, true, false)}});
}

SchemaNode slice() {
  return map({{"field", node(Kind::text)},
              {"point", required(vec3())},
              {"normal", vec3()},
              {"colormap", node(Kind::text)},
              {"range", numbers(2)},
              {"opacity", number(0, 1, true, false)}});
}

SchemaNode volume() {
  SchemaNode pairs = node(Kind::number_pairs);
  return map({{"field", node(Kind::text)},
              {"colormap", node(Kind::text)},
              {"range", required(numbers(2))},
              {"extinction", pairs},
              {"gaussian", map({{"centre", required(number())},
                                {"width", required(positive())},
                                {"peak", required(number(0))}})},
              {"unit_distance", positive()},
              {"shading", node(Kind::boolean)}});
}

SchemaNode render_options() {
  return map({{"step", number(0, 8, true, false)},
              {"volume_step", or_words(number(0, 8, true, false), {"auto"})},
              {"stepping", choice({"fixed", "adaptive"})},
              {"refinement", choice({"linear", "illinois", "bisection", "exact"})},
              {"refine_iterations", integer(0, 16)},
              {"hit_correction", choice({"none", "quadratic"})},
              {"normals", choice({"central", "forward", "none"})},
              {"hit_arithmetic", choice({"float32", "float64"})},
              {"block_size", or_words(integer(0, 1024), {"auto"})},
              {"opaque_threshold", number(0, 1, true, false)},
              {"batch_size", integer(0, vismo::detail::kMaxBatchSize)},
              {"threads", integer(0, 1024)},
              {"backend", choice({"auto", "scalar", "highway", "ve"})},
              {"band_rows", integer(0, 65536)},
              {"jitter", node(Kind::boolean)},
              {"fetch_ghost_layers", node(Kind::boolean)},
              {"volume_integration", choice({"auto", "trapezoid", "preintegrated"})}});
}

SchemaNode view() {
  return map({{"name", required(node(Kind::text))},
              {"eye", vec3()},
              {"target", vec3()},
              {"up", vec3()},
              {"fov", number(0, 180, true, true)},
              {"azimuth", number()},
              {"elevation", number(-90, 90)},
              {"distance", positive()},
              {"center", vec3()},
              {"axis", choice({"x", "y", "z"})},
              {"count", integer(1, 1000)}});
}

SchemaNode scene() {
  return map({{"name", required(node(Kind::text))},
              {"trigger", trigger()},
              {"image", image_size()},
              {"background", vec3(0, 1)},
              {"lighting", map({{"ambient", number(0, 10)}, {"diffuse", number(0, 10)}})},
              {"isosurfaces", sequence(isosurface())},
              {"slices", sequence(slice())},
              {"volume", volume()},
              {"options", render_options()},
              {"views", required(sequence(view()))},
              {"cinema", node(Kind::boolean)}});
}

void collect_paths(const SchemaNode& node, const std::string& prefix, std::vector<std::string>& out) {
  if (node.kind == Kind::sequence) {
    collect_paths(node.element.front(), prefix + "[]", out);
    return;
  }
  if (node.kind != Kind::map) return;
  for (const auto& [key, child] : node.keys) {
    const std::string path = prefix.empty() ? key : prefix + "." + key;
    out.push_back(path);
    collect_paths(child, path, out);
  }
}

}  // namespace

const SchemaNode* SchemaNode::find(const std::string& key) const {
  for (const auto& [name, child] : keys)
    if (name == key) return &child;
  return nullptr;
}

const SchemaNode& config_schema() {
  static const SchemaNode root = map({{"image", image_size()},
                                      {"output", output()},
                                      {"scenes", required(sequence(scene()))}});
  return root;
}

std::vector<std::string> schema_key_paths(const SchemaNode& root) {
  std::vector<std::string> out;
  collect_paths(root, "", out);
  return out;
}

std::string describe_kind(const SchemaNode& node) {
  switch (node.kind) {
    case Kind::map: return "a mapping";
    case Kind::sequence: return "a sequence";
    case Kind::number: return "a number";
    case Kind::integer: return "a whole number";
    case Kind::boolean: return "true or false";
    case Kind::text: return "a string";
    case Kind::choice: return "one of the listed words";
    case Kind::vec3: return "a list of three numbers";
    case Kind::numbers: return "a list of numbers";
    case Kind::integers: return "a list of whole numbers";
    case Kind::number_pairs: return "a list of [value, number] pairs";
  }
  return "a value";
}

}  // namespace vismo::detail
