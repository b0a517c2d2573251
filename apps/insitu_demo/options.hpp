// The demo's command line.
#pragma once

#include <string>

namespace insitu_demo {

struct DemoOptions {
  int nodes = 48;        ///< global nodes per axis of the periodic cube
  int steps = 40;        ///< time steps after the initial state (step 0)
  double courant = 0.5;  ///< dt = courant * spacing / max(|u| + |v| + |w|), in (0, 1]
  std::string config;    ///< the YAML file
  std::string output;    ///< replaces the file's output.directory when given
  bool trap_fp = false;  ///< arm FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW traps
  bool help = false;
};

/// Throws std::invalid_argument naming the flag for an unknown flag, a
/// missing value or a value out of range.
DemoOptions parse_options(int argc, char** argv, std::string default_config);

const char* usage();

}  // namespace insitu_demo
