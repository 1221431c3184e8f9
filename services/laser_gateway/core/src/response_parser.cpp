#include "flydar/laser_gateway/response_parser.hpp"

#include <algorithm>

namespace flydar::laser {
namespace {
constexpr std::uint32_t kMaxSingleResponse = 1024;  // no single response of the protocol is longer
constexpr std::size_t kStandardLookahead = 3;      // nodes that must be valid to regain sync
}  // namespace

ResponseParser::ResponseParser() { buf_.reserve(4096); }

void ResponseParser::feed(std::span<const std::uint8_t> bytes) {
  stats_.bytes += bytes.size();
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  bool progress = true;
  while (progress) {
    switch (mode_) {
      case Mode::SeekDescriptor: progress = step_seek(); break;
      case Mode::Payload: progress = step_payload(); break;
      case Mode::Stream: progress = step_stream(); break;
    }
  }
  if (pos_ > 0) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
}

void ResponseParser::skip_byte() {
  ++pos_;
  ++stats_.bytes_skipped;
  if (mode_ == Mode::Stream) ++skipped_in_stream_;
}

bool ResponseParser::try_descriptor_at(std::size_t pos, bool inside_stream) {
  if (buf_.size() - pos < kDescriptorSize) return false;
  const auto d = parse_descriptor(std::span(buf_).subspan(pos, kDescriptorSize));
  if (!d) return false;
  const auto shape = expected_shape(d->type);
  const bool ok = shape && d->mode == shape->mode &&
                  (d->mode == 1 ? d->size == shape->size : d->size >= shape->size && d->size <= kMaxSingleResponse);
  if (!ok) {
    if (!inside_stream) ++stats_.bad_descriptors;
    return false;
  }
  ++stats_.descriptors;
  pos_ = pos + kDescriptorSize;
  if (inside_stream) flush();
  if (d->mode == 0) {
    pending_ = *d;
    mode_ = Mode::Payload;
    stream_.reset();
    return true;
  }
  const auto format = frame_format_of(d->type);
  if (!format) {
    ++stats_.unsupported_streams;
    mode_ = Mode::SeekDescriptor;
    stream_.reset();
    return true;
  }
  mode_ = Mode::Stream;
  stream_ = format;
  ++stream_number_;
  in_sync_ = true;
  skipped_in_stream_ = 0;
  next_slot_ = 0;
  acquired_ = 0;
  return true;
}

bool ResponseParser::step_seek() {
  while (available() > 0 && buf_[pos_] != kResponseSync1) skip_byte();
  if (available() < kDescriptorSize) return false;
  if (!try_descriptor_at(pos_, false)) skip_byte();
  return true;
}

bool ResponseParser::step_payload() {
  if (available() < pending_.size) return false;
  SingleResponse r;
  r.type = pending_.type;
  r.payload.assign(buf_.begin() + static_cast<std::ptrdiff_t>(pos_),
                   buf_.begin() + static_cast<std::ptrdiff_t>(pos_ + pending_.size));
  pos_ += pending_.size;
  responses_.push_back(std::move(r));
  ++stats_.responses;
  mode_ = Mode::SeekDescriptor;
  return true;
}

bool ResponseParser::step_stream() {
  const FrameFormat format = *stream_;
  const std::size_t fs = frame_size(format);
  const std::uint8_t* p = buf_.data() + pos_;
  bool valid = false;
  if (format == FrameFormat::Standard) {
    const std::size_t need = in_sync_ ? fs : fs * kStandardLookahead;
    if (available() < need) return false;
    valid = standard_node_valid(p);
    for (std::size_t k = 1; valid && !in_sync_ && k < kStandardLookahead; ++k) valid = standard_node_valid(p + k * fs);
  } else {
    if (available() < fs) return false;
    valid = capsule_valid(p, fs);
  }
  if (valid) {
    accept_frame(p);
    pos_ += fs;
    in_sync_ = true;
    return true;
  }
  if (try_descriptor_at(pos_, true)) return true;
  // A descriptor may be arriving (the device restarted its scan): wait for all of its bytes.
  if (p[0] == kResponseSync1 && available() < kDescriptorSize && (available() < 2 || p[1] == kResponseSync2)) {
    return false;
  }
  if (in_sync_) {
    ++stats_.resyncs;
    if (format == FrameFormat::Standard) {
      ++stats_.bad_nodes;
    } else if (capsule_sync_ok(p)) {
      ++stats_.bad_checksums;
    }
  }
  in_sync_ = false;
  skip_byte();
  return true;
}

void ResponseParser::accept_frame(const std::uint8_t* frame) {
  const FrameFormat format = *stream_;
  const std::size_t fs = frame_size(format);
  const std::size_t spf = samples_per_frame(format);
  ++stats_.frames;
  const bool after_gap = skipped_in_stream_ > 0;
  const std::uint64_t lost_frames = (skipped_in_stream_ + fs / 2) / fs;
  const std::uint64_t lost_slots = lost_frames * spf;
  stats_.samples_lost += lost_slots;
  skipped_in_stream_ = 0;

  if (format == FrameFormat::Standard) {
    next_slot_ += lost_slots;
    if (after_gap) gaps_.push_back({stream_number_, next_slot_, static_cast<std::uint32_t>(lost_frames), samples_.size()});
    samples_.push_back({next_slot_, stream_number_, decode_standard_node(frame)});
    ++stats_.samples;
    ++next_slot_;
    acquired_ = next_slot_;
    return;
  }
  if (!held_.empty()) {
    // After discarded bytes the held capsule's successor may be lost even when the byte count
    // says otherwise (dropped bytes): decode it alone rather than against a wrong successor.
    const bool consecutive = !after_gap && !capsule_start_flag(frame);
    emit_held(consecutive ? frame : nullptr);
  }
  next_slot_ += lost_slots;
  held_.assign(frame, frame + fs);
  held_index_ = next_slot_;
  if (after_gap) gaps_.push_back({stream_number_, next_slot_, static_cast<std::uint32_t>(lost_frames), samples_.size()});
  next_slot_ += spf;
  acquired_ = next_slot_;
}

void ResponseParser::emit_held(const std::uint8_t* next) {
  const FrameFormat format = *stream_;
  const std::size_t spf = samples_per_frame(format);
  scratch_.assign(spf, Sample{});
  if (next) last_span_deg_ = capsule_span_deg(held_.data(), next);
  stats_.samples_undecodable += decode_capsule(format, held_.data(), next, last_span_deg_, scratch_);
  for (std::size_t k = 0; k < spf; ++k) samples_.push_back({held_index_ + k, stream_number_, scratch_[k]});
  stats_.samples += spf;
  held_.clear();
}

void ResponseParser::flush() {
  if (!held_.empty() && stream_) emit_held(nullptr);
  held_.clear();
}

void ResponseParser::reset() {
  flush();
  buf_.clear();
  pos_ = 0;
  mode_ = Mode::SeekDescriptor;
  stream_.reset();
  in_sync_ = false;
  skipped_in_stream_ = 0;
  next_slot_ = 0;
  acquired_ = 0;
}

}  // namespace flydar::laser
