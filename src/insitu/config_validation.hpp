// Checks a parsed YAML document against the configuration schema before
// anything is built from it: unknown and duplicate keys, types, ranges.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "config_schema.hpp"

namespace vismo::detail {

/// Throws ConfigError (file, line, column, key path) at the first value of
/// `node` that `schema` does not accept; an unknown key names the closest
/// key the map takes when it is a likely misspelling.
void validate(const YAML::Node& node, const SchemaNode& schema, const std::string& file,
              const std::string& key_path = "");

/// The key of `known` nearest to `key` in edit distance when it is close
/// enough to be a misspelling of it; empty otherwise.
std::string closest_key(const std::string& key, const std::vector<std::string>& known);

}  // namespace vismo::detail
