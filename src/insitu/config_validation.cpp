// Schema validation of a configuration document (see config_schema.cpp).
#include "config_validation.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "yaml_document.hpp"

namespace vismo::detail {
namespace {

using Kind = SchemaNode::Kind;

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string format_number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", v);
  return buffer;
}

std::string range_text(const SchemaNode& s) {
  const std::string lo = std::isinf(s.lo) ? "-inf" : format_number(s.lo);
  const std::string hi = std::isinf(s.hi) ? "inf" : format_number(s.hi);
  return std::string(s.lo_open ? "(" : "[") + lo + ", " + hi + (s.hi_open ? ")" : "]");
}

struct Checker {
  const std::string& file;

  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& message) const {
    fail_at(file, node.Mark(), path, message);
  }

  double finite_number(const YAML::Node& node, const std::string& path, const char* expected) const {
    double value = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value))
      fail(node, path, std::string("expected ") + expected + ", got " + shown(node));
    if (!std::isfinite(value)) fail(node, path, "expected a finite number, got " + node.Scalar());
    return value;
  }

  std::string shown(const YAML::Node& node) const {
    if (node.IsScalar()) return "'" + node.Scalar().substr(0, 40) + "'";
    if (node.IsMap()) return "a mapping";
    if (node.IsSequence()) return "a sequence";
    return "nothing";
  }

  void in_range(const YAML::Node& node, const SchemaNode& s, const std::string& path, double v) const {
    const bool low = s.lo_open ? !(v > s.lo) : !(v >= s.lo);
    const bool high = s.hi_open ? !(v < s.hi) : !(v <= s.hi);
    if (low || high) fail(node, path, node.Scalar() + " is outside " + range_text(s));
  }

  void whole_number(const YAML::Node& node, const SchemaNode& s, const std::string& path) const {
    const double v = finite_number(node, path, s.choices.empty() ? "a whole number" : "a whole number or a listed word");
    if (v != std::floor(v)) fail(node, path, "expected a whole number, got " + node.Scalar());
    in_range(node, s, path, v);
  }

  void list_of_numbers(const YAML::Node& node, const SchemaNode& s, const std::string& path, bool whole) const {
    if (!node.IsSequence()) fail(node, path, "expected " + describe_kind(s) + ", got " + shown(node));
    if (s.count > 0 && node.size() != static_cast<std::size_t>(s.count))
      fail(node, path, "expected " + std::to_string(s.count) + " numbers, got " + std::to_string(node.size()));
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (whole) whole_number(node[i], s, p);
      else in_range(node[i], s, p, finite_number(node[i], p, "a number"));
    }
  }

  void map(const YAML::Node& node, const SchemaNode& s, const std::string& path) const {
    if (!node.IsMap()) fail(node, path, "expected a mapping of keys, got " + shown(node));
    std::set<std::string> seen;
    std::vector<std::string> known;
    for (const auto& [key, child] : s.keys) known.push_back(key);
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) fail(it->first, path, "a key must be a plain word");
      const std::string key = it->first.Scalar();
      const std::string child_path = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) fail(it->first, child_path, "duplicate key");
      const SchemaNode* child = s.find(key);
      if (child == nullptr) {
        const std::string near = closest_key(key, known);
        std::string message = "unknown key";
        message += near.empty() ? " (" + std::to_string(known.size()) + " keys are allowed here, see docs/config.md)"
                                : "; did you mean '" + near + "'?";
        fail(it->first, child_path, message);
      }
      validate(it->second, *child, file, child_path);
    }
    for (const auto& [key, child] : s.keys)
      if (child.required && seen.count(key) == 0)
        fail(node, path, "missing required key '" + key + "'");
  }

  void check(const YAML::Node& node, const SchemaNode& s, const std::string& path) const {
    switch (s.kind) {
      case Kind::map: map(node, s, path); return;
      case Kind::sequence:
        if (!node.IsSequence()) fail(node, path, "expected a sequence (a list of '- ' items), got " + shown(node));
        for (std::size_t i = 0; i < node.size(); ++i)
          validate(node[i], s.element.front(), file, path + "[" + std::to_string(i) + "]");
        return;
      case Kind::number:
        // A number that also takes words (volume_step: auto).
        if (node.IsScalar() && std::find(s.choices.begin(), s.choices.end(), node.Scalar()) != s.choices.end()) return;
        in_range(node, s, path, finite_number(node, path, s.choices.empty() ? "a number" : "a number or a listed word"));
        return;
      case Kind::integer:
        // A whole number that also takes words (block_size: auto).
        if (node.IsScalar() && std::find(s.choices.begin(), s.choices.end(), node.Scalar()) != s.choices.end()) return;
        whole_number(node, s, path);
        return;
      case Kind::boolean: {
        bool value = false;
        if (!node.IsScalar() || !YAML::convert<bool>::decode(node, value))
          fail(node, path, "expected true or false, got " + shown(node));
        return;
      }
      case Kind::text:
        if (!node.IsScalar()) fail(node, path, "expected a string, got " + shown(node));
        return;
      case Kind::choice: {
        if (!node.IsScalar()) fail(node, path, "expected a word, got " + shown(node));
        if (std::find(s.choices.begin(), s.choices.end(), node.Scalar()) != s.choices.end()) return;
        std::string list;
        for (const std::string& c : s.choices) list += (list.empty() ? "" : ", ") + c;
        const std::string near = closest_key(node.Scalar(), s.choices);
        fail(node, path,
             "'" + node.Scalar() + "' is not one of " + list + (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
      case Kind::vec3: {
        SchemaNode three = s;
        three.count = 3;
        list_of_numbers(node, three, path, false);
        return;
      }
      case Kind::numbers: list_of_numbers(node, s, path, false); return;
      case Kind::integers: list_of_numbers(node, s, path, true); return;
      case Kind::number_pairs:
        if (!node.IsSequence()) fail(node, path, "expected a list of [value, number] pairs, got " + shown(node));
        for (std::size_t i = 0; i < node.size(); ++i) {
          SchemaNode pair;
          pair.kind = Kind::numbers;
          pair.count = 2;
          list_of_numbers(node[i], pair, path + "[" + std::to_string(i) + "]", false);
        }
        return;
    }
  }
};

}  // namespace

std::string closest_key(const std::string& key, const std::vector<std::string>& known) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(2, key.size() / 3) + 1;
  for (const std::string& k : known) {
    const std::size_t d = edit_distance(key, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

void validate(const YAML::Node& node, const SchemaNode& schema, const std::string& file,
              const std::string& key_path) {
  Checker{file}.check(node, schema, key_path);
}

}  // namespace vismo::detail
