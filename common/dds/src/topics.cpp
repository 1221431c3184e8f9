#include "flydar/dds/topics.hpp"

namespace flydar::topics {

QosFamily family_of(std::string_view topic) {
  if (topic == kMap) return QosFamily::Latest;
  if (topic == kHealth) return QosFamily::Health;
  return QosFamily::Stream;
}

int stream_depth(std::string_view topic) {
  // About a second of data at the nominal rate, bounded.
  if (topic == kImu || topic == kTruthRate || topic == kTruthPose) return 1000;   // up to 1 kHz
  if (topic == kImuBatch) return 250;                                             // ~200 reads/s
  if (topic == kRate) return 1000;                                                // up to 1 kHz ticks
  if (topic == kLaser || topic == kTruthLaser) return 200;                        // 16 kS/s in ~100-sample batches
  if (topic == kScan || topic == kPose) return 32;                                // ~6-11 Hz
  return 100;
}

}  // namespace flydar::topics
