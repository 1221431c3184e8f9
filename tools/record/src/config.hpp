#pragma once
// Loading the recorder's configuration (RecordingConfig) from YAML; see record.yaml.
#include <string>

#include "flydar/record/recording.hpp"

namespace flydar::record {

// Reads the keys of record.yaml into `config` (unknown key, wrong type or range -> ConfigError).
void load_recording_config(const std::string& path, RecordingConfig& config);

}  // namespace flydar::record
