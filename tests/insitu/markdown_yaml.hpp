// The ```yaml examples of a Markdown page, for the tests that run them.
#pragma once

#include <string>
#include <vector>

inline std::vector<std::string> yaml_blocks(const std::string& markdown) {
  std::vector<std::string> blocks;
  const std::string open = "```yaml\n", close = "```";
  for (std::size_t at = markdown.find(open); at != std::string::npos; at = markdown.find(open, at)) {
    const std::size_t begin = at + open.size();
    const std::size_t end = markdown.find(close, begin);
    blocks.push_back(markdown.substr(begin, end - begin));
    at = end;
  }
  return blocks;
}
