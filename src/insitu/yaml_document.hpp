// Configuration text to a YAML node, with every failure a ConfigError that
// names the file, line and column.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

namespace vismo::detail {

/// The largest configuration accepted, in bytes: a real one is a few kB.
inline constexpr std::size_t kMaxConfigBytes = std::size_t{1} << 20;

/// Throws ConfigError at `mark` (yaml-cpp's 0-based line and column).
[[noreturn]] void fail_at(const std::string& file, const YAML::Mark& mark, const std::string& key_path,
                          const std::string& message);

/// Parses `text` (read from `file`, the name errors use). Throws ConfigError
/// for an empty or oversized document, bytes that are not text, tabs in
/// indentation, nesting deeper than YAML allows here, and any parse error.
YAML::Node parse_yaml(const std::string& text, const std::string& file);

}  // namespace vismo::detail
