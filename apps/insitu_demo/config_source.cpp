#include "config_source.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace insitu_demo {
namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the configuration '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The text with output.directory set. Text yaml-cpp cannot read is passed
// on unchanged, so that the renderer reports its mistake with line and key.
std::string with_output_directory(const std::string& text, const std::string& directory) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return text;
  }
  if (!root.IsMap() || (root["output"] && !root["output"].IsMap())) return text;
  root["output"]["directory"] = directory;
  YAML::Emitter out;
  out << root;
  return out.c_str();
}

}  // namespace

vismo::ConfigSource demo_config(vismo::Communicator& comm, const std::string& path,
                                const std::string& output_directory) {
  if (output_directory.empty()) return vismo::ConfigSource::file(path);
  std::string text;
  vismo::run_collectively(comm, [&] { text = with_output_directory(read_text(path), output_directory); });
  return vismo::ConfigSource::text(text);
}

}  // namespace insitu_demo
