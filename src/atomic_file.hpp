// Files replaced whole: written under a temporary name in the target's
// folder, every write and the close checked, then renamed over the target,
// so a reader (or a process killed mid-write) never sees a part of a file
// at the target's name: it holds the previous complete file or the new one.
#pragma once

#include <cstddef>
#include <string>

namespace vismo::detail {

/// The file that will replace `target`. A regular (or not yet existing)
/// target gets a temporary file next to it (same folder, so the rename cannot
/// cross file systems; hidden; ending in the target's extension for writers
/// that choose the format by name), removed on destruction unless commit()
/// renamed it; a symbolic link's file is replaced, not the link. A target that
/// exists and is no regular file (a device such as /dev/null, a FIFO) is
/// written in place: renaming over it would replace the device.
class ReplacementFile {
 public:
  /// Throws IoError naming `target` when its folder takes no file.
  explicit ReplacementFile(const std::string& target);
  ~ReplacementFile();
  ReplacementFile(const ReplacementFile&) = delete;
  ReplacementFile& operator=(const ReplacementFile&) = delete;

  /// Where the bytes go: the temporary file, or the target written in place.
  const std::string& path() const { return path_; }
  /// Writes all `size` bytes at the current end; throws IoError naming the
  /// target on any short or failed write (disk full, file-size limit, ...).
  void write(const void* bytes, std::size_t size);
  /// Closes the file without committing it, for a writer that opens path()
  /// by name and writes it itself.
  void close_for_writer();
  /// Closes the file (checked: network file systems and quotas report errors
  /// there) and renames it to the target. Throws IoError naming the target.
  void commit();

 private:
  [[noreturn]] void fail(const std::string& what, int error) const;

  std::string target_;
  std::string target_for_rename_;  // the target, or the file its link points to
  std::string path_;
  int fd_ = -1;
  bool in_place_ = false;
  bool committed_ = false;
};

}  // namespace vismo::detail
