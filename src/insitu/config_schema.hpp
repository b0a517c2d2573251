// The configuration's schema as data: every key the parser accepts, its
// type and range, so that validation, "did you mean" and the test that
// every key is documented all read one description.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vismo::detail {

/// One value of the configuration.
struct SchemaNode {
  enum class Kind {
    map,          ///< keys of `keys`, each at most once; others are errors
    sequence,     ///< elements of `element.front()`
    number,       ///< finite, in [lo, hi] (open ends where lo_open / hi_open)
    integer,      ///< whole number in [lo, hi]
    boolean,
    text,         ///< any string
    choice,       ///< one of `choices`
    vec3,         ///< three finite numbers
    numbers,      ///< a list of finite numbers, `count` of them when count > 0
    integers,     ///< a list of whole numbers in [lo, hi]
    number_pairs  ///< a list of [a, b] pairs of finite numbers
  };
  Kind kind = Kind::text;
  std::vector<std::pair<std::string, SchemaNode>> keys;
  std::vector<SchemaNode> element;  // one element schema for sequences
  std::vector<std::string> choices;
  double lo = -1e300, hi = 1e300;
  bool lo_open = false, hi_open = false;
  bool required = false;
  int count = 0;

  /// The schema of `key` in a map; nullptr for a key the map does not take.
  const SchemaNode* find(const std::string& key) const;
};

/// The schema of a whole configuration file (docs/config.md).
const SchemaNode& config_schema();

/// Every key path the schema accepts, sequences written "[]":
/// "scenes[].views[].fov". For the documentation test.
std::vector<std::string> schema_key_paths(const SchemaNode& root);

/// Human name of a kind ("a number", "a mapping", ...), for messages.
std::string describe_kind(const SchemaNode& node);

}  // namespace vismo::detail
