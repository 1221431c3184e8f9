#pragma once
// Logging: spdlog, one logger per service (its name prefixes every line), to stderr.
// Level from --log-level, else FLYDAR_LOG_LEVEL, else "info".
#include <spdlog/spdlog.h>

#include <string>

namespace flydar::log {

// Creates the service's logger and makes it the default. Unknown level names -> std::invalid_argument.
void init(const std::string& service_name, const std::string& level = "");
// Parses trace|debug|info|warn|error|critical|off.
spdlog::level::level_enum parse_level(const std::string& level);

}  // namespace flydar::log
