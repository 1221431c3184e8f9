#pragma once
// Fuzz harnesses: one function per untrusted-input parser. Each takes any byte string and must
// return normally (a parse error is a counted rejection or a documented exception caught inside);
// a crash, a sanitizer report, a hang or an escaped exception is a bug. The same functions back
// the libFuzzer executables (fuzz-<name>, cmake -DFLYDAR_FUZZ=ON with clang) and the unit test
// that replays the committed corpora and crash regressions (test-fuzz-corpus).
#include <cstdint>
#include <span>

namespace flydar::fuzz {

using Input = std::span<const std::uint8_t>;

// MAVLink stream -> frames -> IMU samples (and the same bytes as a .tlog file).
void mavlink_parser(Input data);
// RPLIDAR byte stream -> responses and measurement samples.
void rplidar_parser(Input data);
// CARMEN log text (plain or gzip) -> laser records, line by line and through the file reader.
void carmen_reader(Input data);
// MCAP file -> summary, metadata, attachments, messages, CRC verification (indexed and scanned).
void mcap_reader(Input data);
// YAML text -> ConfigMap -> every core's configuration loader and finish().
void config_loader(Input data);

struct Target {
  const char* name;  // also the corpus folder name: tests/fuzz/corpus/<name>/
  void (*run)(Input);
};
std::span<const Target> targets();

}  // namespace flydar::fuzz
