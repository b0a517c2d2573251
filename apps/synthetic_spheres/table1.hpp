// --table1: the paper's Table 1 (K = 1..4 x s = 1, 1/2, 1/4), its section
// 3.2 stage breakdown and section 3.3 cases, and compositing time per
// strategy, measured on the running process group.
#pragma once

#include <string>

#include "distributed.hpp"
#include "vismo/scene.hpp"

namespace vismo::spheres {

struct Table1Settings {
  Params base;          ///< P, n (K and s are swept)
  std::string view = "front";
  int width = 2048, height = 1024;
  RenderOptions render;
  ImageWriteOptions output_options;  ///< how each frame's PNG is written
  CompositeOptions composite;
  int repeat = 3;               ///< renders per case after one warm-up; the median is reported
  bool composite_only = false;  ///< only the compositing section (--composite-table)
};

/// Collective over the group; prints on rank 0.
void run_table1(ProcessGroup& group, const Table1Settings& settings);

}  // namespace vismo::spheres
