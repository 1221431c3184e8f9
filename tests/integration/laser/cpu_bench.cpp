// bench-laser_nodes: CPU of flydar-laser-gateway and flydar-scan-assembler at the real 16 kHz rate,
// measured on the live rig (simulated RPLIDAR on a pty, DDS between the processes).
//
//   bench-laser_nodes [--seconds S] [--warmup S]
#include <cstdio>

#include "flydar/common/cli.hpp"
#include "flydar/common/frames.hpp"
#include "live_rig.hpp"

int main(int argc, char** argv) {
  using namespace flydar;
  return cli::guarded_main("bench-laser_nodes", [&] {
    double seconds = 30.0, warmup = 5.0;
    CLI::App app{"bench-laser_nodes: CPU of the laser gateway and scan assembler processes at 16 kHz"};
    app.add_option("--seconds", seconds, "real seconds to run")->capture_default_str();
    app.add_option("--warmup", warmup, "seconds before the CPU window opens")->capture_default_str();
    if (auto rc = cli::parse(app, argc, argv)) return *rc;
    const auto r = laser_e2e::run_rig(seconds, warmup);
    std::printf("| process | CPU, %% of one core over %.0f s |\n|---|---|\n", r.window_s);
    std::printf("| flydar-laser-gateway | %.2f |\n| flydar-scan-assembler | %.2f |\n| together | %.2f |\n",
                r.gateway_cpu_percent, r.assembler_cpu_percent, r.gateway_cpu_percent + r.assembler_cpu_percent);
    std::printf("\n%zu scans received; %llu bytes from the device\n", r.scans.size(),
                static_cast<unsigned long long>(r.bytes_from_device));
    return (r.gateway_exit == 0 && r.assembler_exit == 0 && !r.scans.empty()) ? 0 : 1;
  });
}
