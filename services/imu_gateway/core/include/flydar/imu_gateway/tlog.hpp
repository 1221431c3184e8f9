#pragma once
// QGroundControl telemetry logs (.tlog): a sequence of records, each an 8-byte big-endian UTC
// timestamp in microseconds (when the ground station received the packet) followed by one
// MAVLink frame. The reader splits records by the frame's own header; a record whose frame
// does not start where expected is resynchronised by scanning for the next "timestamp close to
// the previous one + start marker" and the skipped bytes are counted.
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <span>
#include <vector>

namespace flydar::mavlink {

struct TlogRecord {
  std::uint64_t utc_us = 0;
  std::vector<std::uint8_t> frame;  // one MAVLink frame as stored (verified later by the parser)
};

class TlogReader {
 public:
  explicit TlogReader(std::istream& in) : in_(in) {}
  // Next record; nullopt at the end of the file.
  std::optional<TlogRecord> next();
  std::uint64_t records() const { return records_; }
  std::uint64_t bytes_skipped() const { return skipped_; }

 private:
  bool fill(std::size_t n);
  bool plausible_at(std::size_t offset) const;
  std::istream& in_;
  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  std::optional<std::uint64_t> last_utc_us_;
  std::uint64_t records_ = 0;
  std::uint64_t skipped_ = 0;
};

void write_tlog_record(std::ostream& out, std::uint64_t utc_us, std::span<const std::uint8_t> frame);

// Length of the frame starting at `p` (from its header), or 0 if `p` is not a start marker or
// fewer than the header's bytes are available.
std::size_t frame_length(std::span<const std::uint8_t> p);

}  // namespace flydar::mavlink
