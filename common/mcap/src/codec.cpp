#include "codec.hpp"

#include <cstring>

namespace flydar::mcap::codec {

void put_u8(Bytes& out, std::uint8_t v) { out.push_back(v); }
void put_u16(Bytes& out, std::uint16_t v) {
  out.push_back(static_cast<std::uint8_t>(v));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
}
void put_u32(Bytes& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_u64(Bytes& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
void put_raw(Bytes& out, ByteSpan b) { out.insert(out.end(), b.begin(), b.end()); }
void put_string(Bytes& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.insert(out.end(), s.begin(), s.end());
}
void put_bytes_u32(Bytes& out, ByteSpan b) {
  put_u32(out, static_cast<std::uint32_t>(b.size()));
  put_raw(out, b);
}
void put_bytes_u64(Bytes& out, ByteSpan b) {
  put_u64(out, b.size());
  put_raw(out, b);
}
void put_string_map(Bytes& out, const KeyValues& m) {
  const std::size_t at = out.size();
  put_u32(out, 0);
  for (const auto& [k, v] : m) {
    put_string(out, k);
    put_string(out, v);
  }
  const auto n = static_cast<std::uint32_t>(out.size() - at - 4);
  for (int i = 0; i < 4; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(n >> (8 * i));
}
void put_u16_u64_map(Bytes& out, const std::map<std::uint16_t, std::uint64_t>& m) {
  put_u32(out, static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    put_u16(out, k);
    put_u64(out, v);
  }
}
void patch_u64(Bytes& out, std::size_t at, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (8 * i));
}

std::uint16_t get_u16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t get_u32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
std::uint64_t get_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

const std::uint8_t* ByteReader::take(std::uint64_t n, const char* field) {
  if (n > remaining()) {
    throw FormatError(std::string(what_) + ": field '" + field + "' needs " + std::to_string(n) + " bytes at byte " +
                      std::to_string(pos_) + " but the record has " + std::to_string(remaining()) + " left");
  }
  const std::uint8_t* p = data_.data() + pos_;
  pos_ += static_cast<std::size_t>(n);
  return p;
}
std::uint8_t ByteReader::u8(const char* field) { return *take(1, field); }
std::uint16_t ByteReader::u16(const char* field) { return get_u16(take(2, field)); }
std::uint32_t ByteReader::u32(const char* field) { return get_u32(take(4, field)); }
std::uint64_t ByteReader::u64(const char* field) { return get_u64(take(8, field)); }
std::string ByteReader::string(const char* field) {
  const std::uint32_t n = u32(field);
  const auto* p = take(n, field);
  return std::string(reinterpret_cast<const char*>(p), n);
}
Bytes ByteReader::bytes_u32(const char* field) {
  const std::uint32_t n = u32(field);
  const auto* p = take(n, field);
  return Bytes(p, p + n);
}
ByteSpan ByteReader::bytes_u64_view(const char* field) {
  const std::uint64_t n = u64(field);
  const auto* p = take(n, field);
  return ByteSpan(p, static_cast<std::size_t>(n));
}
KeyValues ByteReader::string_map(const char* field) {
  const std::uint32_t n = u32(field);
  ByteReader sub(ByteSpan(take(n, field), n), what_);
  KeyValues m;
  while (sub.remaining() > 0) {
    std::string k = sub.string(field);
    std::string v = sub.string(field);
    m.insert_or_assign(std::move(k), std::move(v));
  }
  return m;
}
std::map<std::uint16_t, std::uint64_t> ByteReader::u16_u64_map(const char* field) {
  const std::uint32_t n = u32(field);
  ByteReader sub(ByteSpan(take(n, field), n), what_);
  std::map<std::uint16_t, std::uint64_t> m;
  while (sub.remaining() > 0) {
    const std::uint16_t k = sub.u16(field);
    m.insert_or_assign(k, sub.u64(field));
  }
  return m;
}
ByteSpan ByteReader::rest() {
  ByteSpan r = data_.subspan(pos_);
  pos_ = data_.size();
  return r;
}

}  // namespace flydar::mcap::codec
