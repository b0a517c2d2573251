// The renderer's configuration, as built from a validated YAML document.
#pragma once

#include <string>
#include <vector>

#include "file_name_template.hpp"
#include "triggers.hpp"
#include "views.hpp"
#include "vismo/image_io.hpp"
#include "vismo/scene.hpp"

namespace vismo::detail {

/// What happens to a new image when the output queue is full.
enum class WhenFull { wait, drop_oldest };

struct OutputConfig {
  std::string directory = ".";
  FileNameTemplate name{"{scene}_{view}_{step:6}"};
  std::string format = "png";  ///< the file extension
  ImageWriteOptions write_options;
  bool asynchronous = true;
  int queue_depth = 8;
  WhenFull when_full = WhenFull::wait;
  int writer_threads = 1;
  /// Image k of a publish is composited onto and written by rank k mod ranks.
  bool spread = true;
};

struct SceneConfig {
  std::string name;
  /// Everything but the camera; each view sets that.
  Scene scene;
  std::vector<ViewSpec> views;
  Trigger trigger;
  bool cinema = false;
};

struct RendererConfig {
  std::vector<SceneConfig> scenes;
  OutputConfig output;
};

/// Parses and validates a configuration (`file` names it in errors).
/// Throws ConfigError naming file, line, column and key path.
RendererConfig parse_config(const std::string& text, const std::string& file);

}  // namespace vismo::detail
