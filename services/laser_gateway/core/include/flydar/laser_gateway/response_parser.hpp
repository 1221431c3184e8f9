#pragma once
// Incremental parser of the byte stream an RPLIDAR sends: response descriptors, single responses
// (device info, health, sample rate) and streamed measurement frames (standard nodes and
// capsules), with resynchronisation after corrupt, lost or inserted bytes.
//
// Resynchronisation: a descriptor is looked for byte by byte (A5 5A, a known type with its
// expected size and mode). Inside a stream each frame is validated (standard node: start bits and
// check bit; capsule: sync nibbles and XOR checksum); an invalid frame drops one byte and the
// search goes on. Standard nodes carry only 3 check bits, so after a loss of sync a node is only
// accepted when the two nodes after it are valid too. A descriptor met inside a stream (the device
// restarted its scan) switches to the new stream.
//
// Sample indexes: every frame position is one sample slot (1 per node, 32/96/40 per capsule).
// Bytes discarded inside a stream are turned into lost slots (rounded to whole frames), so indexes
// keep counting device samples across corruption and the sample clock stays right; such slots are
// counted, not emitted. Indexes start at 0 with each stream.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "flydar/laser_gateway/frames.hpp"
#include "flydar/laser_gateway/protocol.hpp"

namespace flydar::laser {

struct IndexedSample {
  std::uint64_t index = 0;   // device sample index since the stream started
  std::uint64_t stream = 0;  // stream number (ResponseParser::stream_number())
  Sample sample;
};

// A frame accepted after discarded bytes: its first sample slot, and the frames assumed lost
// before it (discarded bytes / frame size, rounded). A sample clock can refine the estimate.
struct StreamGap {
  std::uint64_t stream = 0;
  std::uint64_t slot = 0;
  std::uint32_t lost_frames = 0;
  std::size_t position = 0;  // samples().size() when the gap was found: it precedes that sample
};

struct SingleResponse {
  std::uint8_t type = 0;
  std::vector<std::uint8_t> payload;
};

struct ParserStats {
  std::uint64_t bytes = 0;
  std::uint64_t bytes_skipped = 0;        // discarded while looking for a descriptor or a frame
  std::uint64_t descriptors = 0;
  std::uint64_t bad_descriptors = 0;      // A5 5A with an unknown type or a wrong size or mode
  std::uint64_t unsupported_streams = 0;  // measurement streams this parser does not decode (HQ)
  std::uint64_t responses = 0;
  std::uint64_t frames = 0;               // valid measurement frames
  std::uint64_t bad_checksums = 0;        // capsules with good sync nibbles but a wrong checksum
  std::uint64_t bad_nodes = 0;            // standard nodes failing their start or check bits
  std::uint64_t resyncs = 0;              // losses of frame sync inside a stream
  std::uint64_t samples = 0;              // samples emitted
  std::uint64_t samples_lost = 0;         // sample slots lost to discarded bytes
  std::uint64_t samples_undecodable = 0;  // emitted as no return because the next capsule was lost
};

class ResponseParser {
 public:
  ResponseParser();

  // Consumes received bytes. Complete single responses are appended to responses(), samples to
  // samples(); the caller moves them out.
  void feed(std::span<const std::uint8_t> bytes);
  // Emits a held capsule (its successor is missing), then forgets partial input and stream state:
  // the next bytes must start with a descriptor. Call after sending STOP/RESET or reconnecting.
  void reset();
  // Emits a held capsule without waiting for its successor (end of input).
  void flush();

  std::vector<SingleResponse>& responses() { return responses_; }
  std::vector<IndexedSample>& samples() { return samples_; }
  std::vector<StreamGap>& gaps() { return gaps_; }

  // The measurement stream being parsed, if any.
  std::optional<FrameFormat> stream_format() const { return stream_; }
  // Number of the stream (incremented by each measurement descriptor).
  std::uint64_t stream_number() const { return stream_number_; }
  // Sample slots received in complete frames of the current stream (including a held capsule and
  // lost slots): the index the next received sample will have.
  std::uint64_t acquired() const { return acquired_; }
  // Frames accepted so far (all streams); lets a caller see that valid data arrived.
  std::uint64_t frames() const { return stats_.frames; }
  const ParserStats& stats() const { return stats_; }

 private:
  enum class Mode { SeekDescriptor, Payload, Stream };
  // Each returns false when it needs more bytes.
  bool step_seek();
  bool step_payload();
  bool step_stream();
  bool try_descriptor_at(std::size_t pos, bool inside_stream);
  void accept_frame(const std::uint8_t* frame);
  void emit_held(const std::uint8_t* next);
  void skip_byte();
  std::size_t available() const { return buf_.size() - pos_; }

  std::vector<std::uint8_t> buf_;
  std::size_t pos_ = 0;
  Mode mode_ = Mode::SeekDescriptor;
  Descriptor pending_{};
  std::optional<FrameFormat> stream_;
  std::uint64_t stream_number_ = 0;
  bool in_sync_ = false;
  std::uint64_t skipped_in_stream_ = 0;  // bytes discarded since the last accepted frame
  std::uint64_t next_slot_ = 0;          // index of the next frame's first sample
  std::uint64_t acquired_ = 0;
  std::vector<std::uint8_t> held_;       // capsule waiting for its successor
  std::uint64_t held_index_ = 0;
  double last_span_deg_ = 0.0;
  std::vector<Sample> scratch_;
  std::vector<SingleResponse> responses_;
  std::vector<IndexedSample> samples_;
  std::vector<StreamGap> gaps_;
  ParserStats stats_;
};

}  // namespace flydar::laser
