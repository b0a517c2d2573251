#include "atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "vismo/error.hpp"

namespace vismo::detail {
namespace {

// "dir/name.png" -> "dir/.name.png.<pid>-<n>.png": hidden, so listings and
// globs such as *.png skip a file still being written; unique per process
// and call, so concurrent writers of one target never share a temporary.
std::string temp_name(const std::string& target) {
  static std::atomic<unsigned long> counter{0};
  const std::size_t slash = target.rfind('/');
  const std::string folder = slash == std::string::npos ? std::string() : target.substr(0, slash + 1);
  const std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
  const std::size_t dot = name.rfind('.');
  const std::string extension = dot == std::string::npos ? std::string() : name.substr(dot);
  return folder + "." + name + "." + std::to_string(::getpid()) + "-" + std::to_string(counter++) + extension;
}

// The file a symbolic link points to (the link stays), else `target` itself.
std::string resolve_link(const std::string& target) {
  struct stat link_info {};
  if (::lstat(target.c_str(), &link_info) != 0 || !S_ISLNK(link_info.st_mode)) return target;
  char* resolved = ::realpath(target.c_str(), nullptr);
  if (resolved == nullptr) return target;  // a dangling link: replaced by the file
  std::string file = resolved;
  std::free(resolved);
  return file;
}

}  // namespace

ReplacementFile::ReplacementFile(const std::string& target) : target_(target) {
  struct stat info {};
  in_place_ = ::stat(target.c_str(), &info) == 0 && !S_ISREG(info.st_mode);
  if (in_place_) {
    path_ = target;
    fd_ = ::open(target.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
    if (fd_ < 0) fail("cannot open", errno);
    return;
  }
  const std::string file = resolve_link(target);
  // O_EXCL: a name left by another process (a pid reused) is skipped, never shared.
  for (int attempt = 0; fd_ < 0 && attempt < 100; ++attempt) {
    path_ = temp_name(file);
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd_ < 0 && errno != EEXIST) fail("cannot create a temporary file in its folder", errno);
  }
  if (fd_ < 0) fail("cannot create a temporary file in its folder", EEXIST);
  target_for_rename_ = file;
}

ReplacementFile::~ReplacementFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!committed_ && !in_place_ && !path_.empty()) ::unlink(path_.c_str());
}

void ReplacementFile::write(const void* bytes, std::size_t size) {
  const char* next = static_cast<const char*>(bytes);
  while (size > 0) {
    const ssize_t written = ::write(fd_, next, size);
    if (written < 0 && errno == EINTR) continue;
    // 0 bytes written for a non-empty request: no room, without an errno.
    if (written <= 0) fail("writing failed", written < 0 ? errno : ENOSPC);
    next += written;
    size -= static_cast<std::size_t>(written);
  }
}

void ReplacementFile::close_for_writer() {
  const int fd = fd_;
  fd_ = -1;
  if (fd >= 0 && ::close(fd) != 0) fail("closing failed", errno);
}

void ReplacementFile::commit() {
  close_for_writer();
  if (!in_place_ && ::rename(path_.c_str(), target_for_rename_.c_str()) != 0)
    fail("renaming '" + path_ + "' to it failed", errno);
  committed_ = true;
}

void ReplacementFile::fail(const std::string& what, int error) const {
  throw IoError("write_image: '" + target_ + "': " + what + ": " + std::strerror(error));
}

}  // namespace vismo::detail
