// Configuration files: reading, change stamps and sharing rank 0's copy.
#include "config_file.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>

#include "vismo/renderer.hpp"

namespace vismo::detail {

FileStamp stamp_of(const std::string& path) {
  std::error_code ec;
  const auto time = std::filesystem::last_write_time(path, ec);
  if (ec) return {-1, 0};
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return {-1, 0};
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(time.time_since_epoch()).count();
  return {static_cast<std::int64_t>(ns), size};
}

std::optional<std::string> read_config_file(const std::string& path, std::string& failure) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    failure = "is a folder, not a file";
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    failure = std::string("cannot be opened: ") + std::strerror(errno);
    return std::nullopt;
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    failure = "could not be read";
    return std::nullopt;
  }
  return text.str();
}

std::optional<std::string> share_from_rank0(Communicator* comm, const std::optional<std::string>& text,
                                            const std::string& failure, const std::string& file) {
  if (comm == nullptr || comm->size() == 1) {
    if (!failure.empty()) throw ConfigError(file, 0, 0, "", failure);
    return text;
  }
  // One byte of status (0 nothing, 1 text, 2 failure), then the text or message.
  ByteBuffer message;
  if (comm->rank() == 0) {
    const char status = !failure.empty() ? 2 : text ? 1 : 0;
    const std::string& body = !failure.empty() ? failure : text ? *text : failure;
    message.resize(1 + body.size());
    message[0] = static_cast<std::byte>(status);
    std::memcpy(message.data() + 1, body.data(), body.size());
  }
  comm->broadcast(message, 0);
  const auto status = static_cast<char>(message.at(0));
  std::string body(reinterpret_cast<const char*>(message.data()) + 1, message.size() - 1);
  if (status == 2) throw ConfigError(file, 0, 0, "", body);
  if (status == 1) return body;
  return std::nullopt;
}

}  // namespace vismo::detail
