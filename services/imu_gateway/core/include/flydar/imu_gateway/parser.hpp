#pragma once
// Streaming MAVLink v1/v2 frame parser, written from the serialization specification
// (mavlink.io/en/guide/serialization.html).
//
// Bytes go in any chunking; complete, checksum-verified frames come out. Robustness rules:
//  - A start marker begins a candidate frame. For a known message the checksum (with CRC_EXTRA)
//    decides; on a mismatch the parser steps one byte past the marker and scans again, so a
//    corrupted or truncated frame never swallows the good frame that follows it.
//  - A message the gateway does not know (its CRC_EXTRA is unknown, so it cannot be verified) is
//    accepted as a frame only when the byte right after it is another start marker (or the
//    stream ends there); otherwise its marker is treated as garbage.
//  - MAVLink 2 payloads truncated by the sender are zero-filled back to the full length.
//  - A signed frame's 13 signature bytes are skipped (not verified). Unknown incompat flags make
//    the frame unreadable (as the specification requires): it is counted and skipped.
//  - Sequence gaps are counted per (system, component).
#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <vector>

#include "flydar/imu_gateway/frame.hpp"

namespace flydar::mavlink {

struct ParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t frames = 0;              // verified frames of known messages
  std::uint64_t unknown_frames = 0;      // plausible frames of messages the gateway does not know
  std::uint64_t unknown_bytes = 0;       // their bytes
  std::uint64_t bytes_discarded = 0;     // garbage between frames (incl. markers of bad frames)
  std::uint64_t crc_errors = 0;
  std::uint64_t length_errors = 0;       // length impossible for the message
  std::uint64_t unsupported_flags = 0;   // MAVLink 2 incompat flags other than "signed"
  std::uint64_t signed_frames = 0;
  std::uint64_t sequence_gaps = 0;       // frames missing according to sequence numbers
  std::uint64_t sequence_repeats = 0;    // same sequence number twice in a row (duplicates)
};

class Parser {
 public:
  using FrameHandler = std::function<void(const Frame&)>;

  // Feeds bytes; calls `on_frame` for every complete verified frame, in stream order.
  void feed(std::span<const std::uint8_t> bytes, const FrameHandler& on_frame);
  // End of stream: a final unknown-message frame that fills the buffer exactly is accepted;
  // whatever else is buffered is counted as discarded.
  void flush(const FrameHandler& on_frame);

  const ParserStats& stats() const { return stats_; }
  // Gaps counted for one sender.
  std::uint64_t sequence_gaps(std::uint8_t sysid, std::uint8_t compid) const;
  std::size_t buffered() const { return buf_.size() - pos_; }

 private:
  enum class Step { Frame, NeedMore, Skip };
  Step try_frame(bool at_end, const FrameHandler& on_frame);
  void note_sequence(const Frame& f);
  void compact();

  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  ParserStats stats_;
  struct SeqState {
    std::uint8_t last = 0;
    std::uint64_t gaps = 0;
  };
  std::map<std::uint16_t, SeqState> seq_;
};

}  // namespace flydar::mavlink
