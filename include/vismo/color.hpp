// Linear RGB colour.
#pragma once

namespace vismo {

/// Linear RGB in [0, 1].
struct Color {
  float r = 0, g = 0, b = 0;
};

}  // namespace vismo
