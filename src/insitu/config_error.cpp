// vismo::ConfigError: where in which file a configuration went wrong.
#include <string>

#include "vismo/renderer.hpp"

namespace vismo {
namespace {

std::string place(const std::string& file, int line, int column, const std::string& key_path) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!key_path.empty()) out += key_path + ": ";
  return out;
}

}  // namespace

ConfigError::ConfigError(std::string file, int line, int column, std::string key_path, const std::string& message)
    : Error(place(file, line, column, key_path) + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_path_(std::move(key_path)) {}

}  // namespace vismo
