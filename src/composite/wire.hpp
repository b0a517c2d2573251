// Packing plain values into messages and reading them back, with bounds
// checks so that a truncated message throws instead of reading garbage.
#pragma once

#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "vismo/communicator.hpp"

namespace vismo::detail {

class ByteWriter {
 public:
  template <class T>
  void put(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values go on the wire");
    put_bytes(&value, sizeof(T));
  }
  void put_bytes(const void* data, std::size_t bytes) {
    const std::byte* first = static_cast<const std::byte*>(data);
    buffer_.insert(buffer_.end(), first, first + bytes);
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    put_bytes(s.data(), s.size());
  }
  template <class T, class A>
  void put_vector(const std::vector<T, A>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values go on the wire");
    put<std::uint64_t>(v.size());
    put_bytes(v.data(), v.size() * sizeof(T));
  }
  void reserve(std::size_t bytes) { buffer_.reserve(bytes); }
  ByteBuffer take() { return std::move(buffer_); }

 private:
  ByteBuffer buffer_;
};

class ByteReader {
 public:
  /// `what` names the message in errors.
  ByteReader(const ByteBuffer& buffer, const char* what) : buffer_(buffer), what_(what) {}

  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>, "only plain values go on the wire");
    T value;
    get_bytes(&value, sizeof(T));
    return value;
  }
  void get_bytes(void* data, std::size_t bytes) {
    require(bytes);
    if (bytes > 0) std::memcpy(data, buffer_.data() + at_, bytes);
    at_ += bytes;
  }
  std::string get_string() {
    const std::uint64_t n = get<std::uint64_t>();
    require(n);
    std::string s(reinterpret_cast<const char*>(buffer_.data() + at_), n);
    at_ += n;
    return s;
  }
  template <class T, class A = std::allocator<T>>
  std::vector<T, A> get_vector() {
    const std::uint64_t n = get<std::uint64_t>();
    if (n > (buffer_.size() - at_) / (sizeof(T) == 0 ? 1 : sizeof(T))) fail();
    std::vector<T, A> v(n);
    get_bytes(v.data(), n * sizeof(T));
    return v;
  }
  std::size_t remaining() const { return buffer_.size() - at_; }

 private:
  void require(std::size_t bytes) const {
    if (bytes > buffer_.size() - at_) fail();
  }
  [[noreturn]] void fail() const {
    throw Error(std::string(what_) + ": message truncated or corrupt (" + std::to_string(buffer_.size()) + " bytes)");
  }
  const ByteBuffer& buffer_;
  const char* what_;
  std::size_t at_ = 0;
};

}  // namespace vismo::detail
