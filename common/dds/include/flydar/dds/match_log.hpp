#pragma once
// The debug lines dds::Writer and dds::Reader log when their match count changes. A volatile topic
// delivers only what is written after the writer has matched a reader, so a test that must see
// every sample from a freshly started process runs it at debug level (FLYDAR_LOG_LEVEL=debug) and
// waits for writer_match_line(topic, 1) on its stderr (ChildProcess::wait_for_stderr).
#include <spdlog/fmt/fmt.h>

#include <string>
#include <string_view>

namespace flydar::dds {

inline std::string writer_match_line(std::string_view topic, int matched_readers) {
  return fmt::format("writer {}: {} matched reader(s)", topic, matched_readers);
}

inline std::string reader_match_line(std::string_view topic, int matched_writers) {
  return fmt::format("reader {}: {} matched writer(s)", topic, matched_writers);
}

}  // namespace flydar::dds
