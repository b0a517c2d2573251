// Where the renderer's configuration comes from: the YAML file itself, or,
// when the command line names an output folder, the file's text with
// output.directory replaced.
#pragma once

#include <string>

#include "vismo/communicator.hpp"
#include "vismo/renderer.hpp"

namespace insitu_demo {

/// Collective: with an output folder every rank reads the file, and a rank
/// that cannot makes every rank throw the same vismo::CollectiveError.
vismo::ConfigSource demo_config(vismo::Communicator& comm, const std::string& path,
                                const std::string& output_directory);

}  // namespace insitu_demo
