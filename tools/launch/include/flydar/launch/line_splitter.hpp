#pragma once
// Splits a byte stream (a child's stdout/stderr pipe) into lines for prefixing and logging.
// A line longer than max_line is cut into pieces of max_line bytes; "\r\n" loses its '\r'.
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace flydar::launch {

class LineSplitter {
 public:
  using Sink = std::function<void(std::string_view line)>;
  explicit LineSplitter(Sink sink, std::size_t max_line = 64 * 1024) : sink_(std::move(sink)), max_line_(max_line) {}
  void feed(std::string_view bytes);
  // Emits a final line without its newline, if any.
  void flush();

 private:
  void emit(std::string_view line);
  Sink sink_;
  std::size_t max_line_;
  std::string partial_;
};

}  // namespace flydar::launch
