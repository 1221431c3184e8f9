#include "flydar/imu_gateway/parser.hpp"

#include <algorithm>
#include <cstring>
#include <optional>

#include "flydar/imu_gateway/crc.hpp"
#include "flydar/imu_gateway/messages.hpp"

namespace flydar::mavlink {
namespace {
bool is_magic(std::uint8_t b) { return b == kMagicV1 || b == kMagicV2; }
}  // namespace

void Parser::feed(std::span<const std::uint8_t> bytes, const FrameHandler& on_frame) {
  stats_.bytes_in += bytes.size();
  buf_.insert(buf_.end(), bytes.begin(), bytes.end());
  while (pos_ < buf_.size()) {
    if (!is_magic(buf_[pos_])) {
      ++stats_.bytes_discarded;
      ++pos_;
      continue;
    }
    const Step s = try_frame(false, on_frame);
    if (s == Step::NeedMore) break;
    if (s == Step::Skip) {
      ++stats_.bytes_discarded;
      ++pos_;
    }
  }
  compact();
}

void Parser::flush(const FrameHandler& on_frame) {
  while (pos_ < buf_.size()) {
    if (is_magic(buf_[pos_]) && try_frame(true, on_frame) == Step::Frame) continue;
    ++stats_.bytes_discarded;
    ++pos_;
  }
  compact();
}

namespace {

// A candidate frame's header, read without judging it.
struct Header {
  bool v2;
  std::size_t header_len;
  std::size_t total;  // whole frame incl. checksum and signature
  std::uint8_t len;
  std::uint8_t incompat;
  std::uint32_t msgid;
};

std::optional<Header> read_header(const std::uint8_t* p, std::size_t avail) {
  Header h{};
  h.v2 = p[0] == kMagicV2;
  h.header_len = h.v2 ? kHeaderLenV2 : kHeaderLenV1;
  if (avail < h.header_len) return std::nullopt;
  h.len = p[1];
  h.total = h.header_len + h.len + 2;
  if (h.v2) {
    h.incompat = p[2];
    if (h.incompat & kIncompatSigned) h.total += kSignatureLen;
    h.msgid = static_cast<std::uint32_t>(p[7]) | (static_cast<std::uint32_t>(p[8]) << 8) |
              (static_cast<std::uint32_t>(p[9]) << 16);
  } else {
    h.msgid = p[5];
  }
  return h;
}

bool length_possible(const Header& h, const MessageInfo& info) {
  // MAVLink 2 never truncates the first byte; MAVLink 1 carries the base fields (extensions tolerated).
  return h.v2 ? h.len > 0 : (h.len >= info.min_len && h.len <= info.max_len);
}

bool checksum_ok(const std::uint8_t* p, const Header& h, const MessageInfo& info) {
  std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(p + 1, h.header_len - 1 + h.len));
  crc = crc_accumulate(info.crc_extra, crc);
  const std::size_t at = h.header_len + h.len;
  return crc == static_cast<std::uint16_t>(p[at] | (p[at + 1] << 8));
}

enum class Check { Valid, Invalid, NeedMore };

// Is there a complete, verified frame of a known message at p?
Check check_known(const std::uint8_t* p, std::size_t avail) {
  const auto h = read_header(p, avail);
  if (!h) return Check::NeedMore;
  if (h->v2 && (h->incompat & ~kIncompatSigned)) return Check::Invalid;
  const MessageInfo* info = find_message(h->msgid);
  if (!info || !length_possible(*h, *info)) return Check::Invalid;
  if (avail < h->total) return Check::NeedMore;
  return checksum_ok(p, *h, *info) ? Check::Valid : Check::Invalid;
}

}  // namespace

Parser::Step Parser::try_frame(bool at_end, const FrameHandler& on_frame) {
  const std::size_t avail = buf_.size() - pos_;
  const std::uint8_t* p = buf_.data() + pos_;
  const auto h = read_header(p, avail);
  if (!h) return at_end ? Step::Skip : Step::NeedMore;
  if (h->v2 && (h->incompat & ~kIncompatSigned)) {
    ++stats_.unsupported_flags;
    return Step::Skip;
  }
  const MessageInfo* info = find_message(h->msgid);
  // Lengths a genuine frame of this message cannot have: reject without waiting for the rest.
  if (info && !length_possible(*h, *info)) {
    ++stats_.length_errors;
    return Step::Skip;
  }
  if (avail < h->total) return at_end ? Step::Skip : Step::NeedMore;

  if (info) {
    if (!checksum_ok(p, *h, *info)) {
      ++stats_.crc_errors;
      return Step::Skip;
    }
  } else {
    // Unverifiable: plausible only if another frame (or the end of the stream) follows, and no
    // verified frame of a known message starts inside it (a false marker in garbage must not
    // swallow a real frame).
    if (avail == h->total) {
      if (!at_end) return Step::NeedMore;
    } else if (!is_magic(p[h->total])) {
      return Step::Skip;
    }
    for (std::size_t i = 1; i < h->total; ++i) {
      if (!is_magic(p[i])) continue;
      const Check c = check_known(p + i, avail - i);
      if (c == Check::Valid) return Step::Skip;
      if (c == Check::NeedMore && !at_end) return Step::NeedMore;
    }
  }

  Frame f;
  f.version = h->v2 ? Version::V2 : Version::V1;
  f.signed_frame = h->v2 && (h->incompat & kIncompatSigned);
  f.seq = h->v2 ? p[4] : p[2];
  f.sysid = h->v2 ? p[5] : p[3];
  f.compid = h->v2 ? p[6] : p[4];
  f.msgid = h->msgid;
  f.wire_len = h->len;
  std::memcpy(f.payload.data(), p + h->header_len, h->len);  // the rest stays zero (truncation)
  pos_ += h->total;
  note_sequence(f);
  if (f.signed_frame) ++stats_.signed_frames;
  if (info) {
    ++stats_.frames;
    on_frame(f);
  } else {
    ++stats_.unknown_frames;
    stats_.unknown_bytes += h->total;
  }
  return Step::Frame;
}

void Parser::note_sequence(const Frame& f) {
  const std::uint16_t key = static_cast<std::uint16_t>((f.sysid << 8) | f.compid);
  auto [it, fresh] = seq_.try_emplace(key);
  if (!fresh) {
    const std::uint8_t expected = static_cast<std::uint8_t>(it->second.last + 1);
    if (f.seq == it->second.last) {
      ++stats_.sequence_repeats;
    } else if (f.seq != expected) {
      const std::uint64_t gap = static_cast<std::uint8_t>(f.seq - expected);
      it->second.gaps += gap;
      stats_.sequence_gaps += gap;
    }
  }
  it->second.last = f.seq;
}

std::uint64_t Parser::sequence_gaps(std::uint8_t sysid, std::uint8_t compid) const {
  auto it = seq_.find(static_cast<std::uint16_t>((sysid << 8) | compid));
  return it == seq_.end() ? 0 : it->second.gaps;
}

void Parser::compact() {
  if (pos_ == buf_.size()) {
    buf_.clear();
    pos_ = 0;
  } else if (pos_ > 4096) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
}

}  // namespace flydar::mavlink
