// synthetic_spheres --config FILE: the spheres dataset from the flags, the
// scenes, views and output from a vismo::Renderer configuration.
#pragma once

#include <string>

#include "distributed.hpp"
#include "spheres.hpp"

namespace vismo::spheres {

struct ConfigRunSettings {
  std::string path;  ///< the YAML file (docs/config.md)
  int steps = 1;     ///< publishes, at steps 0..steps-1 and time = step
  bool json = false;
};

/// The name the dataset's field is registered under: configurations that
/// render the spheres name it in their `field` keys.
inline constexpr const char* kSpheresFieldName = "distance";

/// Publishes `settings.steps` steps of the dataset through a Renderer made
/// from the file and prints, per step, the images and the time publish
/// blocked (a JSON object with --json). Returns the exit status.
int run_config(ProcessGroup& group, const Params& data, const ConfigRunSettings& settings);

}  // namespace vismo::spheres
