#pragma once
// POSIX file access for the writer and reader (internal): whole writes with optional fsync, and
// positioned reads that check the file size first. Errors throw std::runtime_error naming the path.
#include <cstdint>
#include <string>

#include "flydar/mcap/records.hpp"

namespace flydar::mcap::detail {

class OutputFile {
 public:
  explicit OutputFile(const std::string& path);  // creates or truncates
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  void write(ByteSpan data);
  void sync();
  void close();
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

// A file, or bytes in memory (for fuzzing and tests).
class InputFile {
 public:
  explicit InputFile(const std::string& path);
  InputFile(Bytes data, std::string name);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  std::uint64_t size() const { return size_; }
  // Reads exactly n bytes at offset; throws FormatError if the range is past the end of the file.
  Bytes read(std::uint64_t offset, std::uint64_t n) const;
  void read_into(std::uint64_t offset, std::uint8_t* out, std::uint64_t n) const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
  Bytes memory_;  // used when fd_ < 0
};

}  // namespace flydar::mcap::detail
