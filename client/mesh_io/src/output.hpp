// Output to a file through a large buffer: text pieces, numbers formatted in place (std::to_chars, the shortest
// form that reads back to the same double) and binary values in either byte order. The writers share it.
#pragma once

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace quadify::io::detail {

class Output {
 public:
  static constexpr size_t kBufferBytes = size_t{1} << 20;

  Output() : buffer_(kBufferBytes) {}
  Output(const Output&) = delete;
  Output& operator=(const Output&) = delete;
  ~Output();

  // Creates (truncates) the file; false with error() set when it cannot.
  bool open(const std::filesystem::path& path);
  // Writes what is buffered and closes the file; empty on success, else what went wrong (the first failure).
  std::string close();
  const std::string& error() const { return error_; }

  Output& operator<<(std::string_view s) {
    if (s.size() > buffer_.size() - used_) {
      flush();
      if (s.size() > buffer_.size()) return write_through(s.data(), s.size());
    }
    std::memcpy(buffer_.data() + used_, s.data(), s.size());
    used_ += s.size();
    return *this;
  }
  Output& operator<<(const char* s) { return *this << std::string_view(s); }
  Output& operator<<(char c) {
    room(1);
    buffer_[used_++] = c;
    return *this;
  }
  template <class T>
  requires std::is_arithmetic_v<T> Output& operator<<(T v) {
    room(kNumberBytes);
    char* at = buffer_.data() + used_;
    used_ += static_cast<size_t>(std::to_chars(at, at + kNumberBytes, v).ptr - at);
    return *this;
  }

  // A value's bytes, big-endian when `big_endian` (legacy VTK), else in this machine's order (Gmsh's binary .msh).
  template <class T>
  void binary(T value, bool big_endian) {
    static_assert(std::is_arithmetic_v<T>);
    room(sizeof(T));
    char* at = buffer_.data() + used_;
    std::memcpy(at, &value, sizeof(T));
    if (big_endian != (std::endian::native == std::endian::big)) {
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(at[i], at[sizeof(T) - 1 - i]);
    }
    used_ += sizeof(T);
  }

 private:
  static constexpr size_t kNumberBytes = 32;  // the longest shortest-form double is 24 characters

  void room(size_t bytes) {
    if (bytes > buffer_.size() - used_) flush();
  }
  void flush();
  Output& write_through(const char* data, size_t size);

  std::vector<char> buffer_;
  size_t used_ = 0;
  int fd_ = -1;
  std::string name_;
  std::string error_;
};

}  // namespace quadify::io::detail
