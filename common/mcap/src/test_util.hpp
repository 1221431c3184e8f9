#pragma once
// Helpers of the flydar_mcap tests: temporary files and a small deterministic recording.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "flydar/mcap/reader.hpp"
#include "flydar/mcap/writer.hpp"

namespace flydar::mcap::test {

inline std::string temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("flydar_mcap_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::string file = std::string(info->test_suite_name()) + "." + info->name() + "." + name;
  for (char& c : file) c = c == '/' ? '_' : c;
  return (dir / file).string();
}

inline Bytes read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}
inline void write_file(const std::string& path, ByteSpan data) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data.data()), static_cast<std::streamsize>(data.size()));
}

inline Bytes payload(std::uint32_t i, std::size_t n) {
  Bytes b(n);
  for (std::size_t k = 0; k < n; ++k) b[k] = static_cast<std::uint8_t>((i * 31 + k * 7) & 0xFF);
  return b;
}

// Two topics, `count` messages each, 1 ms apart, interleaved; small chunks so there are many.
struct Sample {
  std::string topic;
  Message message;
};
inline std::vector<Sample> write_sample_file(const std::string& path, int count, WriterOptions o = {}) {
  if (o.chunk_size_bytes == WriterOptions{}.chunk_size_bytes) o.chunk_size_bytes = 2048;
  Writer w(path, o);
  const auto s = w.add_schema("flydar::msg::Test", "omgidl", Bytes{'s'});
  const auto a = w.add_channel(s, "flydar/a", "cdr");
  const auto b = w.add_channel(s, "flydar/b", "cdr", {{"k", "v"}});
  std::vector<Sample> written;
  for (int i = 0; i < count; ++i) {
    for (int c = 0; c < 2; ++c) {
      Message m;
      m.channel_id = c == 0 ? a : b;
      m.sequence = static_cast<std::uint32_t>(i);
      m.log_time = 1'000'000'000ull + static_cast<std::uint64_t>(i) * 1'000'000ull + static_cast<std::uint64_t>(c);
      m.publish_time = m.log_time - 10;
      m.data = payload(static_cast<std::uint32_t>(i * 2 + c), 40 + static_cast<std::size_t>(i % 17));
      w.write(m);
      written.push_back({c == 0 ? "flydar/a" : "flydar/b", m});
    }
  }
  w.close();
  return written;
}

inline std::vector<MessageView> read_all(const Reader& r, const MessageFilter& f = {}) {
  std::vector<MessageView> out;
  auto cursor = r.messages(f);
  MessageView v;
  while (cursor.next(v)) out.push_back(v);
  return out;
}

}  // namespace flydar::mcap::test
