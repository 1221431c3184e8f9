// bench-scan_assembler: processing cost of the laser path at the laser's 16,000 samples/s.
//
//   bench-scan_assembler [--seconds S] [--repeats N]
//
// Measures, side by side in one run (CPU time of this thread, median of N repeats):
//  - the scan assembler core on S seconds of a spin from 6 Hz speeding up by 0.02 Hz/s, rate ticks
//    at 200 Hz, laser blocks of 400 samples: per_sample and paper angle modes, with and without
//    the mounting-offset conversion;
//  - the laser gateway core decoding and timing the same number of samples from an emulated
//    RPLIDAR's ultra-capsule byte stream, fed in 64-byte reads as a serial port delivers them.
// Prints samples/s, the multiple of the real rate, and the share of one core at the real rate.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "flydar/common/cli.hpp"
#include "flydar/common/frames.hpp"
#include "flydar/laser_gateway/gateway.hpp"
#include "flydar/laser_gateway/testing/fake_rplidar.hpp"
#include "flydar/scan_assembler/assembler.hpp"
#include "flydar/scan_assembler/testing/synthetic.hpp"

namespace {
using namespace flydar;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

struct Row {
  std::string name;
  double samples = 0;
  double seconds_median = 0;
  std::size_t outputs = 0;
};

Row measure(const std::string& name, int repeats, double samples, const std::function<std::size_t()>& body) {
  std::vector<double> t;
  std::size_t outputs = 0;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = thread_cpu_s();
    outputs = body();
    t.push_back(thread_cpu_s() - t0);
  }
  return {name, samples, median(t), outputs};
}

}  // namespace

int main(int argc, char** argv) {
  return cli::guarded_main("bench-scan_assembler", [&] {
    double seconds = 60.0;
    int repeats = 7;
    CLI::App app{"bench-scan_assembler: CPU cost of the gateway and assembler cores at 16 kHz"};
    app.add_option("--seconds", seconds, "seconds of data per repeat")->capture_default_str();
    app.add_option("--repeats", repeats, "repeats (the median is printed)")->capture_default_str();
    if (auto rc = cli::parse(app, argc, argv)) return *rc;

    // Assembler input: 6 Hz speeding up slowly.
    scan::testing::SpinProfile spin;
    spin.accel_rad_s2 = hz_to_rad_s(0.02);
    const auto ticks = scan::testing::rate_ticks(spin, seconds + 0.5, 200.0);
    const auto laser = scan::testing::laser_blocks(spin, seconds, 16000.0, 400, 0.05);
    const double n_laser = seconds * 16000.0;
    auto run_assembler = [&](scan::AssemblerConfig c) {
      return [&, c] {
        scan::ScanAssembler a(c);
        std::size_t r = 0, scans = 0;
        for (std::size_t b = 0; b < laser.size(); ++b) {
          while (r < ticks.size() && ticks[r].t_ns <= laser.first_ns[b]) a.add_rate(ticks[r++]);
          a.add_laser(laser.block(b));
          scans += a.take_scans().size();
        }
        return scans;
      };
    };
    scan::AssemblerConfig per_sample;
    scan::AssemblerConfig paper;
    paper.angle_mode = scan::AngleMode::Paper;
    scan::AssemblerConfig offset = per_sample;
    offset.mount_x_m = 0.03;
    offset.mount_y_m = 0.02;

    // Gateway input: the bytes an ultra-capsule stream of the same length takes.
    laser::testing::FakeRplidar device;
    device.receive(laser::encode_request(laser::Command::Stop));
    device.receive(laser::encode_express_scan(2));
    device.stream_frames(static_cast<std::size_t>(n_laser / 96.0));
    const std::vector<std::uint8_t> bytes = device.take_tx();
    auto run_gateway = [&] {
      laser::GatewayConfig gc;
      gc.client.check_health = false;
      gc.client.query_info = false;
      laser::LaserGateway gw(gc);
      std::int64_t now = 1'000'000'000;
      gw.start(now);
      gw.take_tx();
      now += 20'000'000;
      gw.poll(now);  // STOP settled: EXPRESS_SCAN sent, waiting for the stream
      gw.take_tx();
      std::size_t batches = 0;
      for (std::size_t pos = 0; pos < bytes.size(); pos += 64) {
        const std::size_t n = std::min<std::size_t>(64, bytes.size() - pos);
        now += static_cast<std::int64_t>(n) * 39'062;  // 64 bytes at 256000 baud ~ 2.5 ms
        gw.on_bytes(std::span(bytes.data() + pos, n), now);
        gw.poll(now);
        batches += gw.take_batches().size();
      }
      return batches;
    };

    std::vector<Row> rows;
    rows.push_back(measure("assembler, per_sample", repeats, n_laser, run_assembler(per_sample)));
    rows.push_back(measure("assembler, paper", repeats, n_laser, run_assembler(paper)));
    rows.push_back(measure("assembler, per_sample + mounting offset", repeats, n_laser, run_assembler(offset)));
    rows.push_back(measure("gateway core (ultra capsules, 64-byte reads)", repeats, n_laser, run_gateway));

    std::printf("%.0f s of data per repeat (%.0f laser samples), median of %d repeats, CPU time of one thread\n\n",
                seconds, n_laser, repeats);
    std::printf("| %-46s | %14s | %10s | %14s | %8s |\n", "stage", "samples/s", "x 16 kHz", "core @ 16 kHz", "outputs");
    std::printf("|%s|%s|%s|%s|%s|\n", std::string(48, '-').c_str(), std::string(16, '-').c_str(),
                std::string(12, '-').c_str(), std::string(16, '-').c_str(), std::string(10, '-').c_str());
    for (const Row& r : rows) {
      const double rate = r.samples / r.seconds_median;
      std::printf("| %-46s | %14.3g | %10.0f | %13.3f%% | %8zu |\n", r.name.c_str(), rate, rate / 16000.0,
                  100.0 * 16000.0 / rate, r.outputs);
    }
    const double both = 16000.0 / (rows[0].samples / rows[0].seconds_median) +
                        16000.0 / (rows[3].samples / rows[3].seconds_median);
    std::printf("\ngateway + assembler (per_sample) cores at the real rate: %.3f%% of one core\n", 100.0 * both);
    return 0;
  });
}
