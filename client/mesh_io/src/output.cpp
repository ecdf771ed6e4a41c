#include "output.hpp"

#include <cerrno>

#include <fcntl.h>
#include <unistd.h>

namespace quadify::io::detail {

Output::~Output() {
  if (fd_ >= 0) ::close(fd_);
}

bool Output::open(const std::filesystem::path& path) {
  name_ = path.string();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) error_ = name_ + ": cannot open for writing: " + std::strerror(errno);
  return fd_ >= 0;
}

void Output::flush() {
  write_through(buffer_.data(), used_);
  used_ = 0;
}

Output& Output::write_through(const char* data, size_t size) {
  while (size > 0 && error_.empty()) {
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = name_ + ": write error: " + std::strerror(n < 0 ? errno : ENOSPC);
      break;
    }
    data += n;
    size -= static_cast<size_t>(n);
  }
  return *this;
}

std::string Output::close() {
  flush();
  if (fd_ >= 0 && ::close(fd_) != 0 && error_.empty()) error_ = name_ + ": write error: " + std::strerror(errno);
  fd_ = -1;
  return error_;
}

}  // namespace quadify::io::detail
