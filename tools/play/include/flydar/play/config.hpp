#pragma once
// flydar-play's settings and their YAML form (play.yaml); flags override the file.
#include <string>
#include <vector>

namespace flydar::play {

struct PlayConfig {
  double rate = 1.0;                // factor on the original timing
  double start_s = 0.0;             // offset from the first message, s
  double end_s = -1.0;              // offset from the first message, s; < 0: the end
  std::vector<std::string> topics;  // empty: every Flydar topic in the file
  bool loop = false;
  bool fast = false;
  int wait_readers = -1;        // readers to wait for per topic; -1: 1 with fast, else 0
  double wait_s = 10.0;         // how long to wait for them, s
  double ack_timeout_s = 10.0;  // longest wait for acknowledgments, s
};

// Reads the keys of play.yaml into `config` (unknown key, wrong type or range -> ConfigError).
void load_play_config(const std::string& path, PlayConfig& config);

}  // namespace flydar::play
