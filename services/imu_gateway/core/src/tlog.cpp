#include "flydar/imu_gateway/tlog.hpp"

#include "flydar/imu_gateway/frame.hpp"

namespace flydar::mavlink {
namespace {
constexpr std::size_t kStampLen = 8;
constexpr std::uint64_t kMaxStampStepUs = 3600ull * 1000000ull;  // records an hour apart: not plausible

std::uint64_t read_be64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return v;
}
}  // namespace

std::size_t frame_length(std::span<const std::uint8_t> p) {
  if (p.empty()) return 0;
  if (p[0] == kMagicV1) return p.size() < 2 ? 0 : kHeaderLenV1 + p[1] + 2;
  if (p[0] == kMagicV2) {
    if (p.size() < 3) return 0;
    return kHeaderLenV2 + p[1] + 2 + ((p[2] & kIncompatSigned) ? kSignatureLen : 0);
  }
  return 0;
}

bool TlogReader::fill(std::size_t n) {
  if (pos_ > 65536) {
    buf_.erase(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(pos_));
    pos_ = 0;
  }
  while (buf_.size() - pos_ < n) {
    char chunk[8192];
    in_.read(chunk, sizeof chunk);
    const auto got = in_.gcount();
    if (got <= 0) return false;
    buf_.insert(buf_.end(), chunk, chunk + got);
  }
  return true;
}

bool TlogReader::plausible_at(std::size_t offset) const {
  const std::uint8_t* p = buf_.data() + offset;
  if (p[kStampLen] != kMagicV1 && p[kStampLen] != kMagicV2) return false;
  if (!last_utc_us_) return true;
  const std::uint64_t t = read_be64(p);
  const std::uint64_t last = *last_utc_us_;
  return (t >= last ? t - last : last - t) < kMaxStampStepUs;
}

std::optional<TlogRecord> TlogReader::next() {
  for (;;) {
    if (!fill(kStampLen + 3)) {
      skipped_ += buf_.size() - pos_;
      pos_ = buf_.size();
      return std::nullopt;
    }
    if (!plausible_at(pos_)) {
      ++skipped_;
      ++pos_;
      continue;
    }
    const std::size_t len = frame_length(std::span<const std::uint8_t>(buf_).subspan(pos_ + kStampLen));
    if (!fill(kStampLen + len)) {
      skipped_ += buf_.size() - pos_;  // a record cut short at the end of the file
      pos_ = buf_.size();
      return std::nullopt;
    }
    TlogRecord r;
    r.utc_us = read_be64(buf_.data() + pos_);
    const auto* f = buf_.data() + pos_ + kStampLen;
    r.frame.assign(f, f + len);
    pos_ += kStampLen + len;
    last_utc_us_ = r.utc_us;
    ++records_;
    return r;
  }
}

void write_tlog_record(std::ostream& out, std::uint64_t utc_us, std::span<const std::uint8_t> frame) {
  char stamp[kStampLen];
  for (int i = 0; i < 8; ++i) stamp[i] = static_cast<char>((utc_us >> (56 - 8 * i)) & 0xFF);
  out.write(stamp, kStampLen);
  out.write(reinterpret_cast<const char*>(frame.data()), static_cast<std::streamsize>(frame.size()));
}

}  // namespace flydar::mavlink
