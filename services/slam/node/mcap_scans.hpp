#pragma once
// flydar/scan samples (PlanarScan) from an MCAP recording written by flydar-record: the channel's
// CDR bytes deserialised by the generated type (as flydar-play and flydar-eval-run read them), in
// log-time order. No DDS participant: usable offline at full speed.
#include <cstdint>
#include <functional>
#include <string>

#include "Scan.h"

namespace flydar::slam {

struct McapScanCounters {
  std::uint64_t messages = 0;     // flydar/scan messages in the file
  std::uint64_t undecodable = 0;  // of which not a valid PlanarScan serialisation (skipped)
  std::uint64_t problems = 0;     // damaged parts of the file the reader skipped (bad chunks, torn tail)
};

// Calls on_scan for every decodable flydar/scan sample; progress(fraction of the scan messages).
// Throws std::runtime_error if the file cannot be read as MCAP, has no flydar/scan channel, or
// that channel is not CDR of flydar::msg::PlanarScan.
McapScanCounters read_mcap_scans(const std::string& path, const std::function<void(const msg::PlanarScan&)>& on_scan,
                                 const std::function<void(double)>& progress = {});

}  // namespace flydar::slam
