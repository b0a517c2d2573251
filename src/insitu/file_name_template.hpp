// Output file names from a template with {scene} {view} {step} {time}.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace vismo::detail {

/// "{scene}_{view}_{step:6}": {step:W} pads the step with zeros to W
/// digits, {time:.P} prints the time with P decimals ({time}: 6 significant
/// digits); any other text is kept as it is.
class FileNameTemplate {
 public:
  /// Throws std::invalid_argument saying what is wrong (an unknown
  /// placeholder, an unclosed brace, a width out of [1, 20], a '/' or '..').
  explicit FileNameTemplate(const std::string& text);
  std::string expand(const std::string& scene, const std::string& view, std::int64_t step, double time) const;
  const std::string& text() const { return text_; }

 private:
  enum class Part { literal, scene, view, step, time };
  struct Piece {
    Part part = Part::literal;
    std::string literal;
    int width = 0;  // step: zero-padded digits; time: decimals (-1: %g)
  };
  std::string text_;
  std::vector<Piece> pieces_;
};

}  // namespace vismo::detail
