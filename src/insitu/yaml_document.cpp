// Configuration text to a YAML node. The checks before yaml-cpp sees the
// text turn hostile input (binary data, huge files) into one clear message.
#include "yaml_document.hpp"

#include "vismo/renderer.hpp"

namespace vismo::detail {
namespace {

// Line and column (both 1-based) of byte `pos` of `text`.
std::pair<int, int> line_and_column(const std::string& text, std::size_t pos) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < pos && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

[[noreturn]] void fail_at_byte(const std::string& file, const std::string& text, std::size_t pos,
                               const std::string& message) {
  const auto [line, column] = line_and_column(text, pos);
  throw ConfigError(file, line, column, "", message);
}

// Control bytes other than tab, newline and carriage return mean the file is
// not a text file (yaml-cpp would report something obscure about them).
void require_text(const std::string& file, const std::string& text) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
      fail_at_byte(file, text, i, "byte " + std::to_string(c) + " is not text: is this a YAML file?");
  }
}

// YAML forbids tabs in indentation; say so rather than yaml-cpp's guess.
void require_space_indentation(const std::string& file, const std::string& text) {
  bool at_line_start = true;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      at_line_start = true;
    } else if (at_line_start && c == '\t') {
      fail_at_byte(file, text, i, "tab in indentation: YAML indents with spaces");
    } else if (c != ' ') {
      at_line_start = false;
    }
  }
}

}  // namespace

void fail_at(const std::string& file, const YAML::Mark& mark, const std::string& key_path,
             const std::string& message) {
  if (mark.is_null()) throw ConfigError(file, 0, 0, key_path, message);
  throw ConfigError(file, mark.line + 1, mark.column + 1, key_path, message);
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxConfigBytes)
    throw ConfigError(file, 0, 0, "",
                      "is " + std::to_string(text.size()) + " bytes, more than the " +
                          std::to_string(kMaxConfigBytes) + " a configuration may have");
  require_text(file, text);
  require_space_indentation(file, text);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    // yaml-cpp's own depth guard turns deep nesting into one of these too.
    fail_at(file, e.mark, "", "YAML syntax: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw ConfigError(file, 0, 0, "", "is empty: a configuration needs at least 'scenes'");
  return root;
}

}  // namespace vismo::detail
