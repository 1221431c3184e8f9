#include "flydar/common/log.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

#include <cstdlib>
#include <stdexcept>

namespace flydar::log {

spdlog::level::level_enum parse_level(const std::string& level) {
  static const std::pair<const char*, spdlog::level::level_enum> kLevels[] = {
      {"trace", spdlog::level::trace}, {"debug", spdlog::level::debug},       {"info", spdlog::level::info},
      {"warn", spdlog::level::warn},   {"warning", spdlog::level::warn},      {"error", spdlog::level::err},
      {"critical", spdlog::level::critical}, {"off", spdlog::level::off}};
  for (const auto& [name, value] : kLevels) {
    if (level == name) return value;
  }
  throw std::invalid_argument("unknown log level '" + level + "' (trace|debug|info|warn|error|critical|off)");
}

void init(const std::string& service_name, const std::string& level) {
  std::string lvl = level;
  if (lvl.empty()) {
    const char* env = std::getenv("FLYDAR_LOG_LEVEL");
    lvl = env && *env ? env : "info";
  }
  const auto parsed = parse_level(lvl);
  auto existing = spdlog::get(service_name);
  auto logger = existing ? existing : spdlog::stderr_color_mt(service_name);
  logger->set_pattern("[%H:%M:%S.%e] [%n] [%^%l%$] %v");
  logger->set_level(parsed);
  logger->flush_on(spdlog::level::warn);
  spdlog::set_default_logger(logger);
}

}  // namespace flydar::log
