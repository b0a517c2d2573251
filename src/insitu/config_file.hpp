// Reading the configuration text, once on rank 0 for every rank, and
// noticing when the file changed.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vismo/communicator.hpp"

namespace vismo::detail {

/// A file's modification time and size: what is compared before a re-read.
/// mtime -1: the file could not be looked at; -2: no stamp taken.
struct FileStamp {
  std::int64_t mtime_ns = -2;
  std::uintmax_t size = 0;
  bool operator==(const FileStamp& o) const { return mtime_ns == o.mtime_ns && size == o.size; }
};

/// The stamp of `path`; mtime -1 when it cannot be read.
FileStamp stamp_of(const std::string& path);

/// The text of `path`, or nothing with `failure` saying why it cannot be read.
std::optional<std::string> read_config_file(const std::string& path, std::string& failure);

/// Rank 0's text (or rank 0's failure) on every rank: `text` is rank 0's
/// text or nothing, `failure` rank 0's error message. Returns the text, or
/// nothing when rank 0 had none; throws ConfigError with rank 0's message on
/// every rank when it failed. `comm` may be null (one process).
std::optional<std::string> share_from_rank0(Communicator* comm, const std::optional<std::string>& text,
                                            const std::string& failure, const std::string& file);

}  // namespace vismo::detail
