#include "flydar/play/config.hpp"

#include "flydar/common/config.hpp"

namespace flydar::play {

void load_play_config(const std::string& path, PlayConfig& config) {
  ConfigMap m = ConfigMap::load_file(path);
  m.get("rate", config.rate, 1e-6, 1e6);
  m.get("start_s", config.start_s, 0.0, 1e9);
  m.get("end_s", config.end_s, -1.0, 1e9);
  m.get("topics", config.topics);
  m.get("loop", config.loop);
  m.get("fast", config.fast);
  m.get("wait_readers", config.wait_readers, -1, 1000);
  m.get("wait_s", config.wait_s, 0.0, 3600.0);
  m.get("ack_timeout_s", config.ack_timeout_s, 0.0, 3600.0);
  m.finish();
}

}  // namespace flydar::play
