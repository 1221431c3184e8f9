#pragma once
// Little-endian primitives of the MCAP serialisation (internal): a bounds-checked reader over a
// byte span and append helpers. Every read checks the remaining length first and throws
// FormatError naming the field, so a corrupt length can never read out of bounds or allocate more
// than the input holds.
#include <cstdint>
#include <string>
#include <string_view>

#include "flydar/mcap/records.hpp"

namespace flydar::mcap::codec {

void put_u8(Bytes& out, std::uint8_t v);
void put_u16(Bytes& out, std::uint16_t v);
void put_u32(Bytes& out, std::uint32_t v);
void put_u64(Bytes& out, std::uint64_t v);
void put_string(Bytes& out, std::string_view s);  // u32 length + bytes
void put_bytes_u32(Bytes& out, ByteSpan b);       // u32 length + bytes
void put_bytes_u64(Bytes& out, ByteSpan b);       // u64 length + bytes
void put_raw(Bytes& out, ByteSpan b);
void put_string_map(Bytes& out, const KeyValues& m);  // u32 byte length + (string, string)...
void put_u16_u64_map(Bytes& out, const std::map<std::uint16_t, std::uint64_t>& m);
// Overwrites 8 bytes at `at` with v (for lengths known only after the content).
void patch_u64(Bytes& out, std::size_t at, std::uint64_t v);

std::uint16_t get_u16(const std::uint8_t* p);
std::uint32_t get_u32(const std::uint8_t* p);
std::uint64_t get_u64(const std::uint8_t* p);

class ByteReader {
 public:
  // `what` names the record in error messages ("Channel record").
  ByteReader(ByteSpan data, std::string_view what) : data_(data), what_(what) {}
  std::uint8_t u8(const char* field);
  std::uint16_t u16(const char* field);
  std::uint32_t u32(const char* field);
  std::uint64_t u64(const char* field);
  std::string string(const char* field);
  Bytes bytes_u32(const char* field);
  ByteSpan bytes_u64_view(const char* field);
  KeyValues string_map(const char* field);
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(const char* field);
  ByteSpan rest();
  std::size_t remaining() const { return data_.size() - pos_; }
  std::size_t position() const { return pos_; }

 private:
  const std::uint8_t* take(std::uint64_t n, const char* field);
  ByteSpan data_;
  std::size_t pos_ = 0;
  std::string_view what_;
};

}  // namespace flydar::mcap::codec
