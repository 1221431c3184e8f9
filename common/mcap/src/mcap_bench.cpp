// bench-mcap: writer and reader throughput of flydar_mcap on recording-like data, side by side.
// Messages: 70% IMU-sized (120 B), 25% rate-sized (110 B), 5% laser batches (2.4 kB), log times
// 1 ms apart; 1 MiB chunks. Prints the median of 5 runs per case.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "flydar/mcap/reader.hpp"
#include "flydar/mcap/writer.hpp"

namespace {
using namespace flydar::mcap;
using Clock = std::chrono::steady_clock;

struct Msg {
  std::uint16_t channel;
  Bytes data;
};

std::vector<Msg> make_messages(int n) {
  std::mt19937 rng(1);
  std::vector<Msg> out;
  for (int i = 0; i < n; ++i) {
    const int k = i % 20;
    const std::uint16_t ch = k < 14 ? 1 : (k < 19 ? 2 : 3);
    Bytes d(ch == 1 ? 120 : (ch == 2 ? 110 : 2400));
    // Sensor-like content: slowly varying doubles, some noise.
    for (std::size_t j = 0; j < d.size(); ++j)
      d[j] = static_cast<std::uint8_t>(j % 8 < 5 ? (i >> (j % 3)) : rng() & 0x0F);
    out.push_back({ch, std::move(d)});
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main() {
  const int n = 200'000;
  const auto msgs = make_messages(n);
  std::uint64_t payload = 0;
  for (const auto& m : msgs) payload += m.data.size();
  const auto path = (std::filesystem::temp_directory_path() / "flydar_bench.mcap").string();
  std::printf("%d messages, %.1f MB payload, 5 runs each, medians\n\n", n, static_cast<double>(payload) / 1e6);
  std::printf("%-14s %12s %12s %12s %12s %10s\n", "compression", "write MB/s", "read idx MB/s", "read scan MB/s",
              "file MB", "ratio");
  for (Compression c : {Compression::None, Compression::Zstd}) {
    std::vector<double> w, ri, rs;
    double file_mb = 0;
    for (int run = 0; run < 5; ++run) {
      WriterOptions o;
      o.compression = c;
      auto t0 = Clock::now();
      {
        Writer wr(path, o);
        for (int ch = 1; ch <= 3; ++ch) wr.add_channel(0, "t" + std::to_string(ch), "cdr");
        std::uint64_t t = 1'000'000'000;
        std::uint32_t seq = 0;
        for (const auto& m : msgs) {
          t += 1'000'000;
          wr.write(m.channel, seq++, t, t, m.data);
        }
        wr.close();
      }
      w.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      file_mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
      for (bool scan : {false, true}) {
        t0 = Clock::now();
        ReaderOptions ro;
        ro.force_scan = scan;
        Reader r(path, ro);
        auto cursor = r.messages();
        MessageView v;
        std::uint64_t got = 0;
        while (cursor.next(v)) got += v.message.data.size();
        if (got != payload) std::printf("READ MISMATCH\n");
        (scan ? rs : ri).push_back(std::chrono::duration<double>(Clock::now() - t0).count());
      }
    }
    const double mb = static_cast<double>(payload) / 1e6;
    std::printf("%-14s %12.0f %12.0f %12.0f %12.2f %10.2f\n", c == Compression::Zstd ? "zstd (level 3)" : "none",
                mb / median(w), mb / median(ri), mb / median(rs), file_mb, file_mb / mb);
  }
  std::filesystem::remove(path);
  return 0;
}
