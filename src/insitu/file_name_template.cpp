// Parsing and expanding output file-name templates.
#include "file_name_template.hpp"

#include <cinttypes>
#include <cstdio>
#include <stdexcept>

namespace vismo::detail {
namespace {

int parse_width(const std::string& digits, const std::string& placeholder) {
  if (digits.empty() || digits.size() > 2 || digits.find_first_not_of("0123456789") != std::string::npos)
    throw std::invalid_argument("{" + placeholder + "}: the width must be a number from 1 to 20");
  const int w = std::stoi(digits);
  if (w < 1 || w > 20) throw std::invalid_argument("{" + placeholder + "}: the width must be from 1 to 20");
  return w;
}

}  // namespace

FileNameTemplate::FileNameTemplate(const std::string& text) : text_(text) {
  if (text.empty()) throw std::invalid_argument("the file-name template is empty");
  if (text.find('/') != std::string::npos || text.find("..") != std::string::npos)
    throw std::invalid_argument("a file name may not hold '/' or '..' (output.directory says where files go)");
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('{', i);
    if (open != i) {
      pieces_.push_back({Part::literal, text.substr(i, open - i), 0});
      if (open == std::string::npos) break;
    }
    const std::size_t close = text.find('}', open);
    if (close == std::string::npos) throw std::invalid_argument("unclosed '{' in the file-name template");
    const std::string inside = text.substr(open + 1, close - open - 1);
    const std::string name = inside.substr(0, inside.find(':'));
    const std::string format = inside.size() > name.size() ? inside.substr(name.size() + 1) : "";
    if (name == "scene" && format.empty()) pieces_.push_back({Part::scene, "", 0});
    else if (name == "view" && format.empty()) pieces_.push_back({Part::view, "", 0});
    else if (name == "step") pieces_.push_back({Part::step, "", format.empty() ? 0 : parse_width(format, inside)});
    else if (name == "time" && format.empty()) pieces_.push_back({Part::time, "", -1});
    else if (name == "time" && format[0] == '.') pieces_.push_back({Part::time, "", parse_width(format.substr(1), inside)});
    else
      throw std::invalid_argument("unknown placeholder {" + inside +
                                  "}: the template knows {scene}, {view}, {step}, {step:W}, {time}, {time:.P}");
    i = close + 1;
  }
}

std::string FileNameTemplate::expand(const std::string& scene, const std::string& view, std::int64_t step,
                                     double time) const {
  std::string out;
  char buffer[64];
  for (const Piece& p : pieces_) {
    switch (p.part) {
      case Part::literal: out += p.literal; break;
      case Part::scene: out += scene; break;
      case Part::view: out += view; break;
      case Part::step:
        std::snprintf(buffer, sizeof buffer, "%0*" PRId64, p.width, step);
        out += buffer;
        break;
      case Part::time:
        if (p.width < 0) std::snprintf(buffer, sizeof buffer, "%g", time);
        else std::snprintf(buffer, sizeof buffer, "%.*f", p.width, time);
        out += buffer;
        break;
    }
  }
  return out;
}

}  // namespace vismo::detail
