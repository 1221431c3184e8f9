#pragma once
// A minimal JSON writer for the tests' expected values: every value is rendered to text at once.
// Doubles print with 17 significant digits (exact round trip); uint64 print as decimal strings.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace flydar::test_json {

using Json = std::string;

inline Json num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
inline Json num(float v) { return num(static_cast<double>(v)); }
inline Json num(std::int64_t v) { return std::to_string(v); }
inline Json num(std::uint32_t v) { return std::to_string(v); }
inline Json num(std::int32_t v) { return std::to_string(v); }
inline Json num(std::uint16_t v) { return std::to_string(v); }
inline Json num(std::uint8_t v) { return std::to_string(v); }
inline Json num(std::int8_t v) { return std::to_string(v); }
inline Json u64(std::uint64_t v) { return "\"" + std::to_string(v) + "\""; }
inline Json boolean(bool v) { return v ? "true" : "false"; }
inline Json str(const std::string& s) {
  Json o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
      continue;
    }
    o += c;
  }
  return o + "\"";
}
inline Json arr(const std::vector<Json>& items) {
  Json o = "[";
  for (std::size_t i = 0; i < items.size(); ++i) o += (i ? "," : "") + items[i];
  return o + "]";
}
template <typename Seq>
Json arr_of(const Seq& seq) {
  std::vector<Json> items;
  for (const auto& v : seq) items.push_back(num(v));
  return arr(items);
}
inline Json obj(const std::vector<std::pair<std::string, Json>>& fields) {
  Json o = "{";
  for (std::size_t i = 0; i < fields.size(); ++i) o += (i ? "," : "") + str(fields[i].first) + ":" + fields[i].second;
  return o + "}";
}

}  // namespace flydar::test_json
