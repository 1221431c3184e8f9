// Fuzz harness: YAML text through ConfigMap into every core's configuration loader. The only
// accepted failure is a ConfigError (what executables turn into exit code 2).
#include <string>

#include "flydar/common/config.hpp"
#include "flydar/fuzz/targets.hpp"
#include "flydar/imu_gateway/config.hpp"
#include "flydar/laser_gateway/gateway.hpp"
#include "flydar/rate_estimator/config.hpp"
#include "flydar/scan_assembler/config.hpp"

namespace flydar::fuzz {
namespace {

template <typename Config, typename Load>
void load_one(const std::string& text, Load&& load) {
  try {
    ConfigMap map = ConfigMap::from_string(text, "fuzz.yaml");
    Config config;
    load(map, config);
    map.finish();
  } catch (const ConfigError&) {
    // rejected with file, key and line: the documented outcome
  }
}

}  // namespace

void config_loader(Input data) {
  const std::string text(data.begin(), data.end());
  load_one<imu::SampleBuilderConfig>(text, [](ConfigMap& m, imu::SampleBuilderConfig& c) { imu::load(m, c); });
  load_one<rate::RateEstimatorConfig>(text, [](ConfigMap& m, rate::RateEstimatorConfig& c) { rate::load(m, c); });
  load_one<scan::AssemblerConfig>(text,
                                  [](ConfigMap& m, scan::AssemblerConfig& c) { scan::load_assembler_config(m, c); });
  load_one<laser::GatewayConfig>(text,
                                 [](ConfigMap& m, laser::GatewayConfig& c) { laser::load_gateway_config(m, c); });
}

}  // namespace flydar::fuzz
