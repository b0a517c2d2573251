// The exceptions vismo throws: every one derives from vismo::Error.
#pragma once

#include <stdexcept>
#include <string>

namespace vismo {

/// Base of every exception vismo throws. The message names the field, key,
/// path or rank the problem concerns.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

/// A caller handed vismo something it cannot render: bad dimensions, null
/// data, non-finite spacing, a degenerate camera, an empty image, ...
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// Reading or writing a file failed (unwritable path, unknown format, ...).
class IoError : public Error {
 public:
  using Error::Error;
};

}  // namespace vismo
