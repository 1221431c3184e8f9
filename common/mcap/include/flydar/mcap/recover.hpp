#pragma once
// Rewrites an MCAP file through the reader into a complete, indexed file: after a crash the
// recorder's unfinished output (no summary, torn last chunk) becomes a file every MCAP tool opens.
// Schemas, channels, metadata, attachments and every message of every intact chunk are copied;
// what could not be read is listed in the result and in a "flydar.recovery" metadata record.
#include <cstdint>
#include <string>
#include <vector>

#include "flydar/mcap/writer.hpp"

namespace flydar::mcap {

struct RecoverResult {
  std::uint64_t messages = 0;
  std::uint64_t chunks_in = 0;  // chunk records found in the input
  bool input_complete = false;  // the input had a valid footer already
  std::vector<std::string> problems;
};

// Throws std::runtime_error / FormatError if the input cannot be opened or is not MCAP at all.
RecoverResult recover(const std::string& input_path, const std::string& output_path, const WriterOptions& options = {});

}  // namespace flydar::mcap
