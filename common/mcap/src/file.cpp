#include "file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace flydar::mcap::detail {
namespace {
std::string os_error(const std::string& what, const std::string& path) {
  return what + " " + path + ": " + std::strerror(errno);
}
}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(os_error("cannot create", path));
}
OutputFile::~OutputFile() {
  if (fd_ >= 0) ::close(fd_);
}
void OutputFile::write(ByteSpan data) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd_, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(os_error("cannot write", path_));
    }
    done += static_cast<std::size_t>(n);
  }
}
void OutputFile::sync() {
  if (::fsync(fd_) != 0 && errno != EINVAL) throw std::runtime_error(os_error("cannot fsync", path_));
}
void OutputFile::close() {
  if (fd_ < 0) return;
  const int fd = fd_;
  fd_ = -1;
  if (::close(fd) != 0) throw std::runtime_error(os_error("cannot close", path_));
}

InputFile::InputFile(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw std::runtime_error(os_error("cannot open", path));
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw std::runtime_error(os_error("cannot stat", path));
  if (!S_ISREG(st.st_mode)) {
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(path + " is not a regular file");
  }
  size_ = static_cast<std::uint64_t>(st.st_size);
}
InputFile::InputFile(Bytes data, std::string name)
    : path_(std::move(name)), size_(data.size()), memory_(std::move(data)) {}

InputFile::~InputFile() {
  if (fd_ >= 0) ::close(fd_);
}
void InputFile::read_into(std::uint64_t offset, std::uint8_t* out, std::uint64_t n) const {
  if (offset > size_ || n > size_ - offset) {
    throw FormatError("read of " + std::to_string(n) + " bytes at offset " + std::to_string(offset) +
                      " runs past the end of " + path_ + " (" + std::to_string(size_) + " bytes)");
  }
  if (fd_ < 0) {
    std::copy_n(memory_.data() + offset, n, out);
    return;
  }
  std::uint64_t done = 0;
  while (done < n) {
    const ssize_t r = ::pread(fd_, out + done, static_cast<std::size_t>(n - done), static_cast<off_t>(offset + done));
    if (r < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(os_error("cannot read", path_));
    }
    if (r == 0) throw FormatError(path_ + " shrank while being read");
    done += static_cast<std::uint64_t>(r);
  }
}
Bytes InputFile::read(std::uint64_t offset, std::uint64_t n) const {
  if (offset > size_ || n > size_ - offset) read_into(offset, nullptr, n);  // throws the range error
  Bytes b(static_cast<std::size_t>(n));
  read_into(offset, b.data(), n);
  return b;
}

}  // namespace flydar::mcap::detail
